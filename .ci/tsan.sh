#!/usr/bin/env bash
# The ThreadSanitizer part of CI, run by .ci/sanitize.sh after the ASan+UBSan part
# (docs/reliability.md, "Sanitizers"). ThreadSanitizer sees a happens-before edge only where
# instrumented code makes it, and TBB's task handoffs happen inside libtbb: against Debian's
# uninstrumented libtbb12 every parallel_for that fills a vector reads as a race. So this builds
# TBB itself first, from Debian's own source of the installed version (the source package of
# libtbb-dev at exactly its installed version, fetched by `apt-get source` through the
# machine's own configured apt sources, turned into deb-src entries in a private apt
# configuration under build-tsan/apt; apt checks the files against the signed index), with
# oneTBB's -DTBB_SANITIZE=thread, into build-tsan/tbb. Then a third build directory,
# build-tsan, with clang and -DALA_TSAN=ON against that TBB (Embree, uninstrumented, loads the
# same libtbb.so.12), and under it the parallel tests (below). Any report fails the run
# (halt_on_error) but those tests/sanitizers/tsan.supp suppresses, all of one kind: Embree's
# uninstrumented half of its BVH builds' TBB handoffs (the file says why each line is there).
# A canary (TsanCanary.*) checks that a race made on purpose is reported and that a correct TBB
# handoff is not, which fails against an uninstrumented TBB.
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-O1 -gline-tables-only"
phase() {
  echo "tsan: $1 at ${SECONDS} s; CPU time so far (the shell's, then its commands' user sys):"
  times
}

# The source package and version of the installed libtbb-dev (Debian 12: onetbb 2021.8.0-2+deb12u1).
tbb_source=$(dpkg-query -W -f='${source:Package}' libtbb-dev 2>/dev/null || true)
tbb_version=$(dpkg-query -W -f='${source:Version}' libtbb-dev 2>/dev/null || true)
if [ -z "$tbb_source" ] || [ -z "$tbb_version" ]; then
  echo "tsan: libtbb-dev is not installed (run .ci/setup.sh first)" >&2
  exit 1
fi

mkdir -p build-tsan
tbb=$PWD/build-tsan/tbb
stamp=$tbb/.source-version
if [ ! -f "$tbb/lib/cmake/TBB/TBBConfig.cmake" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$tbb_source $tbb_version" ]; then
  # A private apt configuration: the machine's own deb entries, as deb-src, its own lists and
  # cache, so the system's apt state is left as it is.
  apt_dir=$PWD/build-tsan/apt
  rm -rf "$apt_dir" && mkdir -p "$apt_dir/sources.list.d" "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
  for f in /etc/apt/sources.list.d/*.sources; do
    if [ -f "$f" ]; then sed -E 's/^Types:.*/Types: deb-src/' "$f"; echo; fi
  done >"$apt_dir/sources.list.d/deb-src.sources"
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    if [ -f "$f" ]; then sed -nE 's/^deb[[:space:]]/deb-src /p' "$f"; fi
  done >"$apt_dir/sources.list"
  apt_opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=$apt_dir/sources.list.d"
    -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache" -o APT::Sandbox::User=root -q)
  apt-get "${apt_opts[@]}" update >/dev/null ||
    { echo "tsan: apt-get update of the deb-src entries made from /etc/apt failed" >&2; exit 1; }
  src=build-tsan/tbb-src
  rm -rf "$src" && mkdir -p "$src"
  (cd "$src" && apt-get "${apt_opts[@]}" source "$tbb_source=$tbb_version" >/dev/null) ||
    { echo "tsan: apt-get source $tbb_source=$tbb_version failed" >&2; exit 1; }
  src_dir=$(find "$src" -mindepth 1 -maxdepth 1 -type d -name "$tbb_source-*" | head -n 1)
  [ -n "$src_dir" ] && [ -f "$src_dir/CMakeLists.txt" ] ||
    { echo "tsan: apt-get source left no $tbb_source source tree in $src" >&2; exit 1; }
  rm -rf "$tbb" build-tsan/tbb-build
  cmake -S "$src_dir" -B build-tsan/tbb-build -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF \
    -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF "-DCMAKE_INSTALL_PREFIX=$tbb" >/dev/null
  cmake --build build-tsan/tbb-build -j2 >/dev/null
  cmake --install build-tsan/tbb-build >/dev/null
  echo "$tbb_source $tbb_version" >"$stamp"
fi
phase "TBB ($tbb_source $tbb_version) built with ThreadSanitizer"

cmake -S . -B build-tsan -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" -DALA_TSAN=ON "-DTBB_DIR=$tbb/lib/cmake/TBB" \
  "-DCMAKE_BUILD_RPATH=$tbb/lib" -DALA_MPI=OFF -DALA_PYTHON=OFF
cmake --build build-tsan -j2 --target framework_tests lighting_tests tsan_canary
phase "build-tsan built"

# Every test of the framework and the lighting programs (the scheduler, messages and graphs,
# the TBB tiles, photon tracing and maps, the ALA swarm and oracles, determinism over thread
# counts) and the canary, but: the tests that start the `ala` program (Cli*, FrameworkTutorial.*: process-level
# checks of its files, exit codes and signals; the renders inside them are the ones the
# in-process tests run), the end-to-end curves and renders the ASan step leaves out too, two
# single-threaded checks that take over 10 s here, and the programs this build does not make
# (project_tests, bench_tests, the fuzz replays; the Release and ASan steps run them).
skip='Cli|^FrameworkTutorial\.|^(Format|Install)\.|^(Mpi|PathReference|CacheGradients|Energy|Scale|Aov|Leak|Stress)[./]|^ExpressionExamples\.SirInExpressionsMatchesTheCxxSirInDistribution$|^StrictJson\.MarkSubtreeReadIsLinear$|_NOT_BUILT$|^Fuzz\.'
export LD_LIBRARY_PATH=$tbb/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
ctest --test-dir build-tsan --output-on-failure -j2 -E "$skip"
phase "the parallel tests passed under ThreadSanitizer"
