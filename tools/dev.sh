#!/usr/bin/env bash
# The README's two commands, and a few more for developers.
#   tools/dev.sh demo    install what is missing, build, run the default scenario
#   tools/dev.sh test    install what is missing, build, run the whole test suite
#   tools/dev.sh asan    build with AddressSanitizer + UBSan in build-asan/ and run the unit tests
#   tools/dev.sh bench   build and run the benchmarks
# BUILD_DIR (default build/) and JOBS (default: all cores) may be set in the environment.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"  # cache hits across checkouts of the tree

cmd=${1:-}
jobs=${JOBS:-$(nproc)}
build=${BUILD_DIR:-build}

configure_and_build() {  # $1 build dir, rest: extra cmake flags
  local dir=$1
  shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

case "$cmd" in
  demo)
    tools/setup.sh
    configure_and_build "$build"
    shift
    exec "$build/tools/heed" demo "$@"
    ;;
  test)
    tools/setup.sh
    configure_and_build "$build"
    cd "$build"
    exec ctest --output-on-failure -j "$jobs" --timeout 600
    ;;
  asan)
    tools/setup.sh
    configure_and_build build-asan -DHEED_SANITIZE=ON -DHEED_BUILD_BENCHMARKS=OFF \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo
    cd build-asan
    ASAN_OPTIONS=detect_leaks=0 exec ctest --output-on-failure -j "$jobs" --timeout 1200
    ;;
  bench)
    tools/setup.sh
    configure_and_build "$build"
    for b in "$build"/tests/bench/*_bench; do
      "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
    done
    ;;
  *)
    echo "usage: tools/dev.sh demo|test|asan|bench" >&2
    exit 2
    ;;
esac
