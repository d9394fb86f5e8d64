#!/usr/bin/env bash
# The sanitizer step of CI, run by the README's second command (and so by .ci/run) after the
# Release suite (docs/reliability.md, "Sanitizers"). A second build directory, build-asan, with
# clang: AddressSanitizer + UndefinedBehaviorSanitizer (any report fatal) and libFuzzer's
# coverage, -O1 -gline-tables-only (cheap to compile, enough for the reports' stacks). Under it:
# the suite but the tests that take 10 s or more under the sanitizers (the end-to-end renders and
# error curves, the multi-rank runs, the long simulations; the Release suite runs them) and the
# checks that run none of our code (Format, Install); then each fuzz target for
# ALA_FUZZ_SECONDS (default 10) from its seed corpus; then .ci/tsan.sh, the ThreadSanitizer
# build of the parallel tests (a third build directory, build-tsan, against a TBB built with
# ThreadSanitizer). Exits non-zero on any failure or report.
# Its measured times are in docs/reliability.md ("Sanitizers").
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${ALA_FUZZ_SECONDS:-10}
flags="-O1 -gline-tables-only"
phase() {  # the wall seconds so far, then the CPU time (user, sys) of the commands run so far
  # (`times` itself, not in a command substitution: a subshell's children are not the script's)
  echo "sanitize: $1 at ${SECONDS} s; CPU time so far (the shell's, then its commands' user sys):"
  times
}
# Measured in docs/reliability.md ("Sanitizers"): each of these took 10 s or more under ASan.
slow='^(Format|Install)\.|^(Energy|Mpi|PathReference|CacheGradients|Furnace|Scale|PathFurnace|Aov|SimulateCli|ShowCli|RunModelCli|LuddCli|DiffCli|ExpressionExamples|KnnUpkeep|KnnNetwork|PointKdTree|AlaIntegrator|AlaOracle)\.|^(Leak|EveryIntegrator)/|^Scheduler\.(OneAndTwo|ChangingThreads)|^StrictJson\.MarkSubtreeReadIsLinear$|^CliReliability\.Interrupt|^ExpressionColumns\.(Flocking|EveryKind)'

# The Python module is left out (-DALA_PYTHON=OFF): an instrumented extension cannot be loaded
# into the uninstrumented interpreter.
cmake -S . -B build-asan -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" -DALA_SANITIZE=ON -DALA_FUZZ=ON -DALA_PYTHON=OFF
cmake --build build-asan -j2
phase "build-asan built"
export ASAN_OPTIONS=detect_leaks=1:strict_init_order=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j2 -E "$slow"
phase "the suite passed under ASan and UBSan"
for t in strict_json scene model obj checkpoint; do
  work=build-asan/fuzz-run/$t
  rm -rf "$work" && mkdir -p "$work/corpus"
  echo "sanitize: fuzz_$t for ${fuzz_seconds} s"
  build-asan/tests/fuzz/fuzz_$t -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$work/" -print_final_stats=1 "$work/corpus" "tests/fuzz/corpus/$t"
done
phase "the fuzz targets ran clean"
bash .ci/tsan.sh
