#!/usr/bin/env bash
# Our vcm integrator against SmallVCM's, at equal time, on SmallVCM's own default scene
# (scenes/smallvcm-cornell.json, 512x512), both judged against one reference.
#
#   bench/beside-smallvcm.sh --smallvcm PATH [--build DIR] [--out DIR] [--seconds T]
#                            [--rounds R] [--reference-iterations N] [--threads N]
#
# --smallvcm: a SmallVCM binary built outside this repository (docs/benchmarks.md, "Beside
# SmallVCM"); --build: the build folder holding `ala` (default build); --out: where the images
# and the JSON go (default bench-out/beside-smallvcm); --seconds: each run's wall-clock budget
# (default 30); --rounds: rounds, each one run of SmallVCM and one of ours, alternated (default 3);
# --reference-iterations: our vcm's iterations for the reference, both halves together (default
# 1024); --threads: threads for both (default 2; SmallVCM's OpenMP through OMP_NUM_THREADS).
#
# SmallVCM runs with `-t SECONDS` (iterations until that much CPU time of its threads is spent).
# Ours has no time budget, so in each round it renders as many iterations as fit in the wall
# clock SmallVCM just took, from its own wall clock as a + b x iterations (two short runs); every
# wall clock is the whole process (loading, building, rendering, writing). The small mismatch
# left is taken up by comparing error x time (an unbiased or consistent estimator's error falls
# as about 1/time). The reference is two halves of our vcm, different seeds; its floor
# (relMSE(a, b) / 4, the error it adds to any image) is printed and subtracted. SmallVCM writes
# RGBE .hdr files (8 bits of mantissa per channel); its images are judged as they are.
# Prints one JSON object on stdout; exit 0, or 1 on a failure.
set -euo pipefail
cd "$(dirname "$0")/.."

smallvcm= build=build out=bench-out/beside-smallvcm seconds=30 rounds=3 refits=1024 threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --smallvcm) smallvcm=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --reference-iterations) refits=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "beside-smallvcm: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done
[ -x "$smallvcm" ] || { echo "beside-smallvcm: --smallvcm PATH: no executable '$smallvcm'" >&2; exit 1; }
ala=$build/ala
[ -x "$ala" ] || { echo "beside-smallvcm: no ala in $build (cmake --build $build -j2 --target ala)" >&2; exit 1; }
command -v oiiotool >/dev/null || { echo "beside-smallvcm: needs oiiotool (bash .ci/setup.sh installs it)" >&2; exit 1; }
[ $((refits % 2)) -eq 0 ] && [ "$refits" -ge 2 ] || { echo "beside-smallvcm: --reference-iterations must be even and >= 2" >&2; exit 1; }
scene=scenes/smallvcm-cornell.json
mkdir -p "$out"
smallvcm=$(cd "$(dirname "$smallvcm")" && pwd)/$(basename "$smallvcm")

now() { date +%s.%N; }
relmse() { "$ala" compare "$1" "$2" | python3 -c 'import json, sys; print(json.load(sys.stdin)["relmse"])'; }

# The reference: two halves, each cached by its iterations and seed.
half=$((refits / 2))
for seed in 7919 7920; do
  f=$out/reference-vcm-${half}it-seed$seed.exr
  if [ ! -s "$f" ]; then
    echo "beside-smallvcm: rendering the reference half $f" >&2
    t0=$(now)
    "$ala" render "$scene" --integrator vcm --spp "$half" --seed "$seed" --threads "$threads" -o "$f.part.exr" >/dev/null
    mv "$f.part.exr" "$f"
    echo "beside-smallvcm: took $(python3 -c "print(round($(now) - $t0, 1))") s" >&2
  fi
done
half_a=$out/reference-vcm-${half}it-seed7919.exr half_b=$out/reference-vcm-${half}it-seed7920.exr
ref=$out/reference-vcm-${refits}it.exr
[ -s "$ref" ] || oiiotool "$half_a" "$half_b" --add --mulc 0.5 -o "$ref"
floor=$(python3 -c "print($(relmse "$half_a" "$half_b") / 4)")
echo "beside-smallvcm: reference $ref, floor $floor" >&2

# Our wall clock as a + b x iterations, from two short runs (the same image size and threads).
wall() {  # iterations seed output: prints the run's wall-clock seconds
  local t0; t0=$(now)
  "$ala" render "$scene" --integrator vcm --spp "$1" --seed "$2" --threads "$threads" -o "$3" >/dev/null
  python3 -c "print($(now) - $t0)"
}
t4=$(wall 4 1 "$out/calibrate-4.exr") t8=$(wall 8 1 "$out/calibrate-8.exr")
read -r fixed per < <(python3 -c "b = max(1e-3, ($t8 - $t4) / 4); print(max(0.0, $t4 - 4 * b), b)")
echo "beside-smallvcm: ours takes $fixed s + $per s per iteration" >&2

# Each round: SmallVCM for its budget, then ours for as many iterations as fit in SmallVCM's
# measured wall clock (SmallVCM's -t counts the CPU time of all its threads, not wall time).
rows=()
for r in $(seq 1 "$rounds"); do
  t0=$(now)
  OMP_NUM_THREADS=$threads "$smallvcm" -s 0 -a vcm -t "$seconds" -o "$out/smallvcm-$r.hdr" >/dev/null
  ts=$(python3 -c "print($(now) - $t0)")
  iters=$(python3 -c "print(max(1, round(($ts - $fixed) / $per)))")
  to=$(wall "$iters" $((100 + r)) "$out/ours-$r.exr")
  es=$(relmse "$out/smallvcm-$r.hdr" "$ref") eo=$(relmse "$out/ours-$r.exr" "$ref")
  echo "beside-smallvcm: round $r: smallvcm $ts s relmse $es; ours $iters iterations $to s relmse $eo" >&2
  rows+=("$r $ts $es $to $eo $iters")
done

python3 - "$floor" "$refits" "$seconds" "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" "${rows[@]}" <<'PY'
import json, statistics, sys
floor, refits, seconds, commit = float(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
runs, ratios = [], []
for row in sys.argv[5:]:
    r, ts, es, to, eo, iters = row.split()
    ts, es, to, eo, iters = float(ts), float(es), float(to), float(eo), int(iters)
    cs, co = es - floor, eo - floor
    # The two wall clocks are close, not equal: the rest is taken up by error x time (an
    # unbiased or consistent estimator's error falls as about 1/time).
    ratio = (co * to) / (cs * ts) if cs > 0 and co > 0 else None
    ratios.append(ratio)
    runs.append({"round": int(r), "smallvcm": {"seconds": ts, "relmse": es, "corrected": cs},
                 "ours": {"seconds": to, "iterations": iters, "relmse": eo, "corrected": co},
                 "corrected_ratio_ours_over_smallvcm": co / cs if cs > 0 else None,
                 "ours_over_smallvcm_equal_time": ratio})
ok = [x for x in ratios if x is not None]
print(json.dumps({"scene": "scenes/smallvcm-cornell.json", "commit": commit, "seconds": seconds,
                  "reference": {"integrator": "vcm", "iterations": refits, "floor": floor},
                  "runs": runs,
                  "ours_over_smallvcm_equal_time_median": statistics.median(ok) if ok else None}, indent=2))
PY
