#!/usr/bin/env bash
# Reproduces the results table of README.md and docs/results.md: `ala-bench error-time` on every
# scene of the benchmark set (128x128, 2 threads, every rung the mean of 3 seeds, against a
# two-half reference that the bench renders on its first run and caches: path-traced, VCM for the
# caustics scene), then the table rewritten between the `reproduce:begin` and `reproduce:end`
# markers of both files.
#
#   bench/reproduce.sh [--build DIR] [--out DIR] [--seeds S] [--reference-integrator I]
#                      [--integrators LIST] [--no-write]
#
# --build: the build folder holding ala-bench (default build); --out: where each scene's JSON,
# CSV and plot go (default bench-out/reproduce); --seeds: seeds per rung (default 3);
# --reference-integrator: path, bdpt or vcm for every scene's reference instead of each scene's
# own (below); --integrators: the methods compared (default path,pm,ala,vcm); --no-write: print
# the table only. The references are cached in
# $ALA_REFERENCE_CACHE, else DIR/reference-cache (docs/benchmarks.md). Run it on an idle machine:
# the ratios are timings. Exit status 0, or 1 if a benchmark failed (a refusal, exit 3, is a row
# "not judged").
set -euo pipefail
cd "$(dirname "$0")/.."

build=build out=bench-out/reproduce seeds=3 write=1 refint= integrators=path,pm,ala,vcm
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --reference-integrator) refint=$2; shift 2 ;;
    --integrators) integrators=$2; shift 2 ;;
    --no-write) write=0; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done
bench=$build/ala-bench
[ -x "$bench" ] || { echo "reproduce: no ala-bench in $build (cmake --build $build -j2 --target ala-bench)" >&2; exit 1; }
command -v python3 >/dev/null || { echo "reproduce: needs python3 (bash .ci/setup.sh installs it)" >&2; exit 1; }
mkdir -p "$out"

# The benchmark set, each scene's reference samples and the integrator that renders its
# reference: the fewest samples that judge every rung of pm and ala (the diffuse room's error is
# large; the Cornell box's top rungs need 32,768). The path tracer cannot converge on the
# caustics scene (a small bulb seen through glass and a mirror: docs/benchmarks.md), so VCM
# renders its reference; --reference-integrator overrides the column for every scene.
rows=(
  "scenes/cornell-box.json 32768 path"
  "scenes/diffuse-room.json 2048 path"
  "scenes/two-rooms.json 16384 path"
  "scenes/caustics.json 8192 vcm"
)

start=$SECONDS
results=()
for row in "${rows[@]}"; do
  read -r scene spp integrator <<<"$row"
  name=$(basename "$scene" .json)
  json=$out/$name.json
  args=(error-time "$scene" --quick --threads 2 --integrators "$integrators" --reference-spp "$spp"
        --reference-integrator "${refint:-$integrator}" --seeds "$seeds")
  echo "reproduce: ala-bench ${args[*]} --out $out" >&2
  t0=$SECONDS
  status=0
  "$bench" "${args[@]}" --out "$out" >"$json.part" || status=$?
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
    echo "reproduce: ala-bench error-time $scene failed (exit $status)" >&2
    exit 1
  fi
  mv "$json.part" "$json"
  echo "reproduce: $scene took $((SECONDS - t0)) s (exit $status)" >&2
  results+=("$json|$status|${args[*]}")
done
total=$((SECONDS - start))

commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "+local changes" || true)
table=$(python3 - "$commit$dirty" "$(date -u +%Y-%m-%d)" "$total" "${results[@]}" <<'PY'
import json, sys
commit, date, total, rows = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]

def fmt(x, digits=2):
    return "—" if x is None else f"{x:.{digits}f}"

lines = ["| scene | ALA / pm, time at equal error | ALA / path, time at equal error | ALA / VCM, time at equal error | pm / VCM, time at equal error | ALA / pm, memory at equal error | read at corrected relMSE | reference (floor) | command |",
         "|---|---|---|---|---|---|---|---|---|"]
notes = []
for row in rows:
    path, status, command = row.split("|", 2)
    d = json.load(open(path))
    t, m = d["equal_error_time_ratio"], d["equal_error_memory_ratio"]
    ref = d["reference"]
    at = t["read_at"].get("ala_over_pm", {})
    level = at.get("relmse")
    scene = d["scene"].split("/")[-1].removesuffix(".json")
    if t["ala_over_pm"] is None and t["ala_over_path"] is None:
        cells = ["not judged: its errors are below 5 x this reference's floor (docs/results.md, Open limits)",
                 "—", "—", "—", "—", "—"]
    else:
        cells = [fmt(t["ala_over_pm"]), fmt(t["ala_over_path"], 3), fmt(t.get("ala_over_vcm")),
                 fmt(t.get("pm_over_vcm")), fmt(m["ala_over_pm"], 3),
                 "—" if level is None else f"{level:.5f}"]
    lines.append(f"| {scene} | " + " | ".join(cells) +
                 f" | {ref['spp']} spp {ref.get('integrator', 'path')} ({ref['floor']:.1e}) | `ala-bench {command}` |")
    for key in ("ala_over_pm", "ala_over_path", "ala_over_vcm", "pm_over_vcm"):
        reason = t["read_at"].get(key, {}).get("reason")
        if t.get(key) is None and reason and not reason.startswith("not run"):
            notes.append(f"{scene}, {key.replace('_over_', ' / ').replace('ala', 'ALA').replace('vcm', 'VCM')}: {reason}.")
lines.append("")
if notes:
    lines += ["Where a ratio is missing (—):", ""] + [f"- {n}" for n in notes] + [""]
lines.append(f"Measured by `bench/reproduce.sh` at commit {commit} on {date}, 2 threads, "
             f"128x128, every rung the mean of {json.load(open(rows[0].split('|')[0]))['seeds']} seeds; "
             f"the whole run took {total // 60} min {total % 60} s.")
print("\n".join(lines))
PY
)
echo "$table"
echo "reproduce: total $total s" >&2

if [ "$write" -eq 1 ]; then
  for doc in README.md docs/results.md; do
    python3 - "$doc" "$table" <<'PY'
import sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
begin, end = "<!-- reproduce:begin -->", "<!-- reproduce:end -->"
if begin not in text or end not in text:
    sys.exit(f"reproduce: {path} has no {begin} ... {end} block")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path + ".part", "w").write(head + begin + "\n" + table + "\n" + end + tail)
PY
    mv "$doc.part" "$doc"
    echo "reproduce: rewrote the table in $doc" >&2
  done
fi
