#!/usr/bin/env bash
# The README's two commands, and a few more for developers.
#   tools/dev.sh demo    install what is missing, build, run the default scenario
#   tools/dev.sh test    install what is missing, build, run the whole test suite
#   tools/dev.sh asan    build with AddressSanitizer + UBSan in build-asan/ and run the unit tests
#   tools/dev.sh bench   build and run the benchmarks
#   tools/dev.sh fuzz [SECONDS]  build the libFuzzer targets with clang in build-fuzz/ and run
#                        each for SECONDS (default 60) on its seed corpus, under nice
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
  fuzz)
    seconds=${2:-60}
    tools/setup.sh
    CC=clang CXX=clang++ cmake -S . -B build-fuzz -DHEED_BUILD_FUZZ=ON -DHEED_BUILD_TESTS=OFF \
        -DHEED_BUILD_BENCHMARKS=OFF -DHEED_BUILD_SIM=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    cmake --build build-fuzz -j "$jobs" --target heed_fuzzers
    # Each target grows its own working corpus from the committed seeds (tests/fuzz/corpus/NAME,
    # never written); findings land in build-fuzz/fuzz-findings/. One line per target at the end.
    summary=()
    failed=0
    for bin in build-fuzz/tests/fuzz/fuzz_*; do
      name=$(basename "$bin")
      name=${name#fuzz_}
      work=build-fuzz/fuzz-corpus/$name
      findings=build-fuzz/fuzz-findings/$name
      mkdir -p "$work" "$findings"
      log=build-fuzz/fuzz-$name.log
      echo "fuzz: $name for ${seconds}s"
      if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
         UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
         nice -n 10 "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
             -dict="tests/fuzz/dict/$name.dict" -artifact_prefix="$findings/" -print_final_stats=1 \
             "$work" "tests/fuzz/corpus/$name" >"$log" 2>&1; then
        result=ok
      else
        result="FINDING (see $log, $findings/)"
        failed=1
      fi
      runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
      summary+=("$(printf '%-20s %10s executions in %4ss  %s' "$name" "$runs" "$seconds" "$result")")
    done
    printf '%s\n' "${summary[@]}"
    exit $failed
    ;;
  *)
    echo "usage: tools/dev.sh demo|test|asan|bench|fuzz [SECONDS]" >&2
    exit 2
    ;;
esac
