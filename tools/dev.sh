#!/usr/bin/env bash
# The README's two commands, and a few more for developers.
#   tools/dev.sh demo    install what is missing, build, run the default scenario
#   tools/dev.sh test    install what is missing, build, run the whole test suite and sanitize-ci 2
#                        (what CI runs; HEED_TEST_SANITIZE=0 leaves sanitize-ci out)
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
# CI (.ci/run) is `test` on a clean clone (README.md, "Sanitizers", "What CI runs"): from a cold
# cache on 2 idle cores with the packages installed, about 706 s: the Release build and the
# sanitizer step's clang build (at nice 10 beside it) 440 s, ctest -j2 211 s, the sanitizer tests
# and fuzzing about 55 s; with CI set and an empty ccache, ccache is left out (every compilation
# would miss and pay its preprocessing). Builds here are unity builds (HEED_UNITY_BUILD).
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"  # cache hits across checkouts of the tree

cmd=${1:-}
jobs=${JOBS:-$(nproc)}
build=${BUILD_DIR:-build}

configure_and_build() {  # $1 build dir, rest: extra cmake flags
  local dir=$1
  shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DHEED_UNITY_BUILD=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

# clang with ASan + UBSan (float-cast-overflow included: gcc's UBSan lacks it) and libFuzzer's
# coverage instrumentation over the whole build, in build-sanitize/: one build for the sanitized
# unit tests and the fuzz targets. The simulator (OSMesa) is left out: its tests run in the
# ordinary build, and its renderer would dominate the build time.
# -O1 and line tables only (-gline-tables-only, CMakeLists.txt): ASan's usual level, and stack
# traces with file and line, for less compile time than RelWithDebInfo's -O2 -g.
configure_sanitize() {
  # Debug information would make ccache hash the build directory: other checkouts then miss.
  export CCACHE_NOHASHDIR=1
  # HEED_TEST_PCH=OFF: clang's precompiled header records its file times, which ccache's cached
  # copy would not match.
  CC=clang CXX=clang++ cmake -S . -B build-sanitize -DHEED_BUILD_FUZZ=ON -DHEED_BUILD_TESTS=ON \
      -DHEED_TEST_PCH=OFF -DHEED_UNITY_BUILD=ON \
      -DHEED_BUILD_BENCHMARKS=OFF -DHEED_BUILD_SIM=OFF -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_FLAGS_RELEASE='-O1 -DNDEBUG' -DCMAKE_CXX_FLAGS_RELEASE='-O1 -DNDEBUG' "$@" \
      >/dev/null
}

# A fresh CI machine (CI set, nothing in the cache): every compilation misses, and each miss
# costs ccache's own preprocessing on top of the compiler (about a tenth of a compilation here).
ccache_off_on_a_fresh_ci_machine() {
  if [ -n "${CI:-}" ] && command -v ccache >/dev/null &&
     [ "$(ccache --print-stats 2>/dev/null | awk '$1 == "files_in_cache" {print $2}')" = 0 ]; then
    echo "dev.sh: CI with an empty ccache: compiling without it"
    export CCACHE_DISABLE=1
  fi
}

# Runs each fuzz target for $1 seconds (or $3 executions, when given) at nice $2 on its committed
# seeds (tests/fuzz/corpus/NAME, never written) and a working corpus
# (build-sanitize/fuzz-corpus/NAME) that grows from run to run; findings land in
# build-sanitize/fuzz-findings/NAME. $4 targets at a time (default 1: one after another; a
# target is one process on one core). The targets are FUZZ_TARGETS (names without fuzz_, in that
# order) or all. One line per target at the end: executions, wall and CPU seconds, result.
# libFuzzer executes every input of the corpora before it starts mutating, whatever the time
# limit, so a committed input that fails fails here too.
fuzz_one() {  # $1 name, $2 seconds, $3 niceness, $4 executions (0: no limit); writes its line
  local name=$1 seconds=$2 niceness=$3 max_runs=$4 bin work findings log result runs started
  local took cpu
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
  fi
  took=$(($(date +%s) - started))
  cpu=$(awk '{printf "%.0f", $1 + $2}' "$log.cpu" 2>/dev/null || echo '?')
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  printf '%-20s %10s executions in %4ss (%ss of CPU)  %s\n' "$name" "$runs" "$took" "$cpu" \
      "$result" >"build-sanitize/fuzz-$name.result"
}

run_fuzzers() {
  local seconds=$1 niceness=$2 max_runs=${3:-0} parallel=${4:-1} failed=0 name names bin running=0
  if [ -n "${FUZZ_TARGETS:-}" ]; then
    read -r -a names <<<"$FUZZ_TARGETS"
  else
    names=()
    for bin in build-sanitize/tests/fuzz/fuzz_*; do names+=("$(basename "$bin" | sed 's/^fuzz_//')"); done
  fi
  for name in "${names[@]}"; do
    rm -f "build-sanitize/fuzz-$name.result"
    if [ "$running" -ge "$parallel" ]; then
      wait -n || true
      running=$((running - 1))
    fi
    fuzz_one "$name" "$seconds" "$niceness" "$max_runs" &
    running=$((running + 1))
  done
  wait || true
  for name in "${names[@]}"; do
    if [ -f "build-sanitize/fuzz-$name.result" ]; then
      cat "build-sanitize/fuzz-$name.result"
      grep -q '  ok$' "build-sanitize/fuzz-$name.result" || failed=1
    else
      echo "$name: no result"
      failed=1
    fi
  done
  return $failed
}

# The unit-test targets of the sanitizer build (every MODULE_tests and *_test target) whose name
# matches $1: not the command line's tests (tools_*, calibrate_cli), which need the simulator.
sanitized_test_targets() {
  cmake --build build-sanitize --target help |
      sed -n 's/^\.\.\. \([a-z0-9_]*_tests\{0,1\}\)$/\1/p' |
      grep -v -e '^tools_' -e '^hardware_calibrate_cli_test$' | grep -E "$1"
}

# Builds the unit-test targets matching $1 and the fuzz targets in build-sanitize/.
sanitized_build() {
  local targets=$1 tests
  # Called as `... || status=1`, where `set -e` does not apply: each failure returns. The first
  # configure empties the group: a group cached by an earlier run can name targets that no
  # longer exist (then the configure itself would fail).
  configure_sanitize -DHEED_BUILD_GROUP= || return 1
  mapfile -t tests < <(sanitized_test_targets "$targets")
  [ ${#tests[@]} -gt 0 ] || { echo "sanitize: no test target matches $targets" >&2; return 1; }
  # One goal for make (CMakeLists.txt, HEED_BUILD_GROUP): several --targets would be built one
  # after another, each single-file test without parallelism.
  configure_sanitize "-DHEED_BUILD_GROUP=$(IFS=';'; echo "${tests[*]};heed_fuzzers")" || return 1
  cmake --build build-sanitize -j "$jobs" --target heed_build_group || return 1
}

# Runs the tests of build-sanitize/ whose ctest name matches $1 (not $2) with halt_on_error,
# then each fuzz target for $3 seconds at nice $4, $jobs targets at a time.
sanitized_run() {
  local names=$1 except=$2 seconds=$3 niceness=$4 status=0
  (cd build-sanitize &&
   ASAN_OPTIONS=halt_on_error=1:detect_leaks=0 \
   UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
   ctest --output-on-failure -j "$jobs" --timeout 600 -R "$names" -E "$except") || status=1
  run_fuzzers "$seconds" "$niceness" 0 "$jobs" || status=1
  return $status
}

sanitized_tests_and_fuzz() {  # sanitized_build $1, then sanitized_run $2 $3 $4 $5
  sanitized_build "$1" || return 1
  sanitized_run "$2" "$3" "$4" "$5"
}

# What never runs in the sanitizer build: tests of targets not built, the command line's, the
# MCAP read-back (Node.js) and the scenarios (both need the simulator).
sanitize_never='_NOT_BUILT|^tools\.|^hardware\.CalibrateCli|read_back|^scenario\.'

# The unit tests of the modules that read files and device replies (sanitize-ci): common (the
# checked conversion), io (session folders), scenes (scenarios), scoring (MOT text, the metrics),
# hardware (SVS and OpenCV calibrations, the PTU-D46 and TrackerPod replies, the devices behind
# fakes); the fuzz targets need the same libraries.
sanitize_ci_targets='^((common|io|scenes|scoring|hardware)_tests|hardware_trackerpod_umockdev_test)$'
# Their ctest names; not the fuzz.NAME replays of the committed corpora, which each fuzz run
# executes anyway before it mutates, nor the calibration from the real chessboard pairs (seconds
# of corner detection each, under ASan; sanitize-libs leaves them out too).
sanitize_ci_names='^(common|io|scenes|scoring|hardware)\.'
sanitize_ci_except="$sanitize_never|^hardware\.calibrate_test|^hardware\.CalibrateRun"

case "$cmd" in
  demo)
    tools/setup.sh
    configure_and_build "$build"
    shift
    exec "$build/tools/heed" demo "$@"
    ;;
  test)
    # The ordinary build and every test, then the readers' sanitizer step (sanitize-ci 2,
    # README.md "Sanitizers"; HEED_TEST_SANITIZE=0 leaves it out). Its clang build starts first
    # at nice 10, beside the ordinary build and tests: it gets the CPU they leave (configure,
    # the last links, tests that wait on a device's timeout) and the rest after them.
    tools/setup.sh
    ccache_off_on_a_fresh_ci_machine
    status=0
    sanitize=${HEED_TEST_SANITIZE:-1}
    if [ "$sanitize" != 0 ]; then
      mkdir -p build-sanitize
      # Its own session, so that a failure of the ordinary build can stop it whole.
      setsid nice -n 10 tools/dev.sh sanitize-ci-build >build-sanitize/build.log 2>&1 &
      sanitize_pid=$!
      trap 'kill -- -$sanitize_pid 2>/dev/null || true' EXIT
    fi
    configure_and_build "$build"
    (cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 600) || status=$?
    if [ "$sanitize" != 0 ]; then
      echo "dev.sh test: waiting for the sanitizer build (build-sanitize/build.log)"
      if wait "$sanitize_pid"; then
        trap - EXIT
        sanitized_run "$sanitize_ci_names" "$sanitize_ci_except" 2 0 || status=1
      else
        trap - EXIT
        echo "dev.sh test: the sanitizer build failed; the end of build-sanitize/build.log:" >&2
        tail -n 40 build-sanitize/build.log >&2
        status=1
      fi
    fi
    exit $status
    ;;
  sanitize-ci-build)
    # What `test` starts beside the ordinary build: sanitize-ci's build alone.
    sanitized_build "$sanitize_ci_targets"
    ;;
  sanitize-ci)
    # The input readers' part of the sanitizer step (README.md, "Sanitizers"): their unit tests
    # under clang ASan + UBSan, then each fuzz target SECONDS (default 2) after replaying its
    # corpora.
    seconds=${2:-2}
    tools/setup.sh
    sanitized_tests_and_fuzz "$sanitize_ci_targets" "$sanitize_ci_names" "$sanitize_ci_except" \
        "$seconds" 0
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
    # The unit-test executables only (every MODULE_tests and *_test target), not heed, heed-view
    # or the scenarios.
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
