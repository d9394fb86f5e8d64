#!/usr/bin/env bash
# The ThreadSanitizer part of CI, run by .ci/sanitize.sh after the ASan+UBSan part
# (docs/reliability.md, "Sanitizers"). ThreadSanitizer sees a happens-before edge only where
# instrumented code makes it, and TBB's task handoffs happen inside libtbb: against Debian's
# uninstrumented libtbb12 every parallel_for that fills a vector reads as a race. So this builds
# TBB itself first, from Debian's own source of the installed version (onetbb 2021.8.0, its
# orig tarball from the Debian archive, checked against the checksum of Debian's .dsc), with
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
tbb_version=2021.8.0
tbb_tarball=onetbb_${tbb_version}.orig.tar.xz
tbb_sha256=7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef
tbb_url=${ALA_TBB_SOURCE_URL:-http://deb.debian.org/debian/pool/main/o/onetbb/$tbb_tarball}
phase() {
  echo "tsan: $1 at ${SECONDS} s; CPU time so far (the shell's, then its commands' user sys):"
  times
}

installed=$(dpkg-query -W -f='${Version}' libtbb-dev 2>/dev/null || true)
case "$installed" in
  "$tbb_version"-*) ;;
  *) echo "tsan: libtbb-dev is '$installed', this script builds TBB $tbb_version: update tbb_version and tbb_sha256" >&2
     exit 1 ;;
esac

mkdir -p build-tsan
tbb=$PWD/build-tsan/tbb
if [ ! -f "$tbb/lib/cmake/TBB/TBBConfig.cmake" ]; then
  src=build-tsan/tbb-src
  rm -rf "$src" && mkdir -p "$src"
  if [ ! -f "build-tsan/$tbb_tarball" ]; then
    curl -fsSL --retry 3 -o "build-tsan/$tbb_tarball.part" "$tbb_url" ||
      { echo "tsan: cannot download $tbb_url (set ALA_TBB_SOURCE_URL to a mirror of it)" >&2; exit 1; }
    mv "build-tsan/$tbb_tarball.part" "build-tsan/$tbb_tarball"
  fi
  echo "$tbb_sha256  build-tsan/$tbb_tarball" | sha256sum -c - ||
    { echo "tsan: build-tsan/$tbb_tarball does not match Debian's checksum" >&2; rm -f "build-tsan/$tbb_tarball"; exit 1; }
  tar -xf "build-tsan/$tbb_tarball" -C "$src" --strip-components=1
  cmake -S "$src" -B build-tsan/tbb-build -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF \
    -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF "-DCMAKE_INSTALL_PREFIX=$tbb" >/dev/null
  cmake --build build-tsan/tbb-build -j2 >/dev/null
  cmake --install build-tsan/tbb-build >/dev/null
fi
phase "TBB $tbb_version built with ThreadSanitizer"

cmake -S . -B build-tsan -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" -DALA_TSAN=ON "-DTBB_DIR=$tbb/lib/cmake/TBB" \
  "-DCMAKE_BUILD_RPATH=$tbb/lib" -DALA_MPI=OFF
cmake --build build-tsan -j2 --target framework_tests lighting_tests tsan_canary
phase "build-tsan built"

# Every test of the framework and the lighting programs (the scheduler, messages and graphs,
# the TBB tiles, photon tracing and maps, the ALA swarm and oracles, determinism over thread
# counts) and the canary, but: the tests that start the `ala` program (Cli*: process-level
# checks of its files, exit codes and signals; the renders inside them are the ones the
# in-process tests run), the end-to-end curves and renders the ASan step leaves out too, two
# single-threaded checks that take over 10 s here, and the programs this build does not make
# (project_tests, bench_tests, the fuzz replays; the Release and ASan steps run them).
skip='Cli|^(Format|Install)\.|^(Mpi|PathReference|CacheGradients|Energy|Scale|Aov|Leak|Stress)[./]|^ExpressionExamples\.SirInExpressionsMatchesTheCxxSirInDistribution$|^StrictJson\.MarkSubtreeReadIsLinear$|_NOT_BUILT$|^Fuzz\.'
export LD_LIBRARY_PATH=$tbb/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
ctest --test-dir build-tsan --output-on-failure -j2 -E "$skip"
phase "the parallel tests passed under ThreadSanitizer"
