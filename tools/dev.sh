#!/usr/bin/env bash
# The README's two commands, and a few more for developers.
#   tools/dev.sh demo    install what is missing, build, run the default scenario
#   tools/dev.sh test    install what is missing, build, run the whole test suite (what CI runs);
#                        with HEED_TEST_SANITIZE=1 then sanitize-ci too
#   tools/dev.sh sanitize-ci [SECONDS]  the unit tests of the readers of files and device replies
#                        under clang ASan + UBSan, each fuzz target SECONDS (default 2)
#   tools/dev.sh sanitize-libs [SECONDS]  the sanitizer step: unit tests of the parsing, image,
#                        tracker, io, scoring, hardware and loop code under clang ASan + UBSan,
#                        each fuzz target SECONDS (default 3); not in CI (README, "Sanitizers")
#   tools/dev.sh asan    build with AddressSanitizer + UBSan in build-asan/ and run the unit tests
#   tools/dev.sh bench   build and run the benchmarks
#   tools/dev.sh sanitize [SECONDS]  every unit test that needs no simulator under clang ASan +
#                        UBSan, then each fuzz target SECONDS (default 5) on its corpus
#                        (build-sanitize/; sanitize-libs is a part of it)
#   tools/dev.sh fuzz [SECONDS] [RUNS]  the libFuzzer targets (build-sanitize/), each for
#                        SECONDS (default 60) or RUNS executions, whichever comes first, on its
#                        seed corpus, one after another at nice FUZZ_NICE (default 10);
#                        FUZZ_TARGETS="mot scenario" picks targets and their order
#   tools/dev.sh soak [MINUTES] [RUNS]  the soak benchmark (README.md, "Soak")
#   tools/dev.sh screenshot OUT_DIR [REPORT.html...]  full-page PNGs of reports as headless
#                        Chromium shows them (NAME.png, and NAME_1.png ... in 1400-pixel pieces;
#                        default: the demo's report, run first if missing), with the browser
#                        test's checks (tests/tools/report_browser.js)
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

# clang with ASan + UBSan (float-cast-overflow included: gcc's UBSan lacks it) and libFuzzer's
# coverage instrumentation over the whole build, in build-sanitize/: one build for the sanitized
# unit tests and the fuzz targets. The simulator (OSMesa) is left out: its tests run in the
# ordinary build, and its renderer would dominate the build time.
configure_sanitize() {
  # -g (RelWithDebInfo) would make ccache hash the build directory: other checkouts then miss.
  export CCACHE_NOHASHDIR=1
  CC=clang CXX=clang++ cmake -S . -B build-sanitize -DHEED_BUILD_FUZZ=ON -DHEED_BUILD_TESTS=ON \
      -DHEED_BUILD_BENCHMARKS=OFF -DHEED_BUILD_SIM=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" \
      >/dev/null
}

# Runs each fuzz target for $1 seconds (or $3 executions, when given) at nice $2 on its committed
# seeds (tests/fuzz/corpus/NAME, never written) and a working corpus
# (build-sanitize/fuzz-corpus/NAME) that grows from run to run; findings land in
# build-sanitize/fuzz-findings/NAME. The targets are FUZZ_TARGETS (names without fuzz_, in that
# order) or all. One line per target at the end: executions, wall and CPU seconds, result.
run_fuzzers() {
  local seconds=$1 niceness=$2 max_runs=${3:-0} summary=() failed=0 name work findings log
  local result runs names bin started took cpu
  if [ -n "${FUZZ_TARGETS:-}" ]; then
    read -r -a names <<<"$FUZZ_TARGETS"
  else
    names=()
    for bin in build-sanitize/tests/fuzz/fuzz_*; do names+=("$(basename "$bin" | sed 's/^fuzz_//')"); done
  fi
  for name in "${names[@]}"; do
    bin=build-sanitize/tests/fuzz/fuzz_$name
    work=build-sanitize/fuzz-corpus/$name
    findings=build-sanitize/fuzz-findings/$name
    mkdir -p "$work" "$findings"
    log=build-sanitize/fuzz-$name.log
    echo "fuzz: $name for ${seconds}s$([ "$max_runs" -gt 0 ] && echo " or $max_runs executions")"
    started=$(date +%s)
    # The CPU seconds too (bash's time, user + sys): under nice on a busy machine they, not the
    # wall time, say how much fuzzing a target got.
    if { TIMEFORMAT='%U %S'; time ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
       UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
       nice -n "$niceness" "$bin" -max_total_time="$seconds" -runs="$((max_runs > 0 ? max_runs : -1))" \
           -timeout=10 -rss_limit_mb=2048 \
           -dict="tests/fuzz/dict/$name.dict" -artifact_prefix="$findings/" -print_final_stats=1 \
           "$work" "tests/fuzz/corpus/$name" >"$log" 2>&1; } 2>"$log.cpu"; then
      result=ok
    else
      result="FINDING (see $log, $findings/)"
      failed=1
    fi
    took=$(($(date +%s) - started))
    cpu=$(awk '{printf "%.0f", $1 + $2}' "$log.cpu" 2>/dev/null || echo '?')
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
    summary+=("$(printf '%-20s %10s executions in %4ss (%ss of CPU)  %s' "$name" "$runs" "$took" \
        "$cpu" "$result")")
  done
  printf '%s\n' "${summary[@]}"
  return $failed
}

# The unit-test targets of the sanitizer build (every *_test target) whose name matches $1: not
# the command line's tests (tools_*, calibrate_cli), which need the simulator.
sanitized_test_targets() {
  cmake --build build-sanitize --target help |
      sed -n 's/^\.\.\. \([a-z0-9_]*_test\)$/\1/p' |
      grep -v -e '^tools_' -e '^hardware_calibrate_cli_test$' | grep -E "$1"
}

# Builds the unit-test targets matching $1 and the fuzz targets in build-sanitize/, runs the
# tests whose ctest name matches $2 (not $3) with halt_on_error, then each fuzz target for $4
# seconds at nice $5.
sanitized_tests_and_fuzz() {
  local targets=$1 names=$2 except=$3 seconds=$4 niceness=$5 tests status=0
  # Called as `... || status=1`, where `set -e` does not apply: each failure returns.
  configure_sanitize || return 1
  mapfile -t tests < <(sanitized_test_targets "$targets")
  [ ${#tests[@]} -gt 0 ] || { echo "sanitize: no test target matches $targets" >&2; return 1; }
  # One goal for make (CMakeLists.txt, HEED_BUILD_GROUP): several --targets would be built one
  # after another, each single-file test without parallelism.
  configure_sanitize "-DHEED_BUILD_GROUP=$(IFS=';'; echo "${tests[*]};heed_fuzzers")" || return 1
  cmake --build build-sanitize -j "$jobs" --target heed_build_group || return 1
  (cd build-sanitize &&
   ASAN_OPTIONS=halt_on_error=1:detect_leaks=0 \
   UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
   ctest --output-on-failure -j "$jobs" --timeout 600 -R "$names" -E "$except") || status=1
  run_fuzzers "$seconds" "$niceness" || status=1
  return $status
}

# What never runs in the sanitizer build: tests of targets not built, the command line's, the
# MCAP read-back (Node.js) and the scenarios (both need the simulator).
sanitize_never='_NOT_BUILT|^tools\.|^hardware\.CalibrateCli|read_back|^scenario\.'

# The unit tests of the readers of files and device replies (sanitize-ci): the checked
# conversion, session folders, scenarios, MOT text, SVS and OpenCV calibrations, the PTU-D46 and
# TrackerPod replies (the fuzz targets need the same libraries).
sanitize_ci_targets='^(common_checked_number|io_[a-z_]+|scenes_scenario|scoring_mot_io|hardware_(svs_params|stereo_calibration|ptu46|trackerpod_protocol|trackerpod_umockdev))_test$'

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
    # The readers' sanitizer step (sanitize-ci, README.md "Sanitizers") is a second, clang build:
    # about 500 CPU seconds from a cold cache, which with the ordinary build and tests comes to
    # about CI's 10-minute budget on 2 cores, so it runs only with HEED_TEST_SANITIZE=1 until
    # measured on the CI machine. Run sanitize-libs before merging image, parsing or device code.
    status=0
    (cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 600) || status=$?
    if [ "${HEED_TEST_SANITIZE:-0}" = 1 ]; then
      tools/dev.sh sanitize-ci 2 || status=1
    fi
    exit $status
    ;;
  sanitize-ci)
    # The input readers' part of the sanitizer step (README.md, "Sanitizers"): their unit tests
    # under clang ASan + UBSan, the fuzz corpora replayed, each fuzz target SECONDS (default 2).
    seconds=${2:-2}
    tools/setup.sh
    sanitized_tests_and_fuzz "$sanitize_ci_targets" '^(common|io|scenes|scoring|hardware|fuzz)\.' \
        "$sanitize_never|^hardware\.calibrate_test" "$seconds" 0
    ;;
  sanitize-libs)
    # The unit tests of the libraries that read files, images and device replies, under clang
    # ASan + UBSan, and each fuzz target SECONDS (default 3).
    seconds=${2:-3}
    tools/setup.sh
    sanitized_tests_and_fuzz '^(common|tracker|io|scenes|scoring|hardware|loop)_' \
        '^(common|tracker|io|scenes|scoring|hardware|loop|fuzz)\.' \
        "$sanitize_never|^hardware\.calibrate_test|^hardware\.CalibrateRun" "$seconds" 0
    ;;
  screenshot)
    out=${2:?usage: tools/dev.sh screenshot OUT_DIR [REPORT.html...]}
    shift 2
    reports=("$@")
    if [ ${#reports[@]} -eq 0 ]; then
      if [ ! -f out/demo/report.html ]; then
        tools/setup.sh
        configure_and_build "$build"
        "$build/tools/heed" demo >/dev/null
      fi
      reports=(out/demo/report.html)
    fi
    exec node tests/tools/report_browser.js --screenshot "$out" --tiles "${reports[@]}"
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
    configure_sanitize
    cmake --build build-sanitize -j "$jobs" --target heed_fuzzers
    run_fuzzers "$seconds" "${FUZZ_NICE:-10}" "${3:-0}"
    ;;
  sanitize)
    # Before merging image, parsing or device code (README.md, "Sanitizers"): the unit tests built with
    # clang ASan + UBSan, then each fuzz target for SECONDS (default 5) on its committed corpus.
    seconds=${2:-5}
    tools/setup.sh
    # The unit-test executables only (every *_test target), not heed, heed-view or the scenarios.
    sanitized_tests_and_fuzz '.' '.' "$sanitize_never" "$seconds" 0
    ;;
  soak)
    # A benchmark, not a test (README.md, "Soak"): MINUTES (default 60) of a paced simulated run
    # with memory sampled, then RUNS (default 1000) short scenario runs of the heed binary.
    minutes=${2:-60}
    runs=${3:-1000}
    tools/setup.sh
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHEED_BUILD_BENCHMARKS=ON >/dev/null
    cmake --build "$build" -j "$jobs" --target heed heed_soak
    status=0
    "$build/tests/soak/heed_soak" --minutes "$minutes" --out "$build/soak/long" || status=1
    tests/soak/short_runs.sh "$build/tools/heed" "$runs" "$build/soak/short" || status=1
    exit $status
    ;;
  *)
    echo "usage: tools/dev.sh demo|test|asan|bench|sanitize [SECONDS]|fuzz [SECONDS]|soak [MINUTES] [RUNS]|screenshot OUT_DIR [REPORT...]" >&2
    exit 2
    ;;
esac
