#!/usr/bin/env bash
# Signals end heed's runs as README.md says: SIGINT, SIGTERM, SIGHUP and SIGQUIT end `run`,
# `run --record`, `replay`, `live` and `record --camera` after the current frame with every
# output written (metrics.json whole, the recording replayable), exit 128 + signal.
# (That the pan/tilt is stopped on every way out is tested with a fake unit in
# tests/loop/stop_test.cc: the binary has no fake unit to ask.)
# Usage: signals_test.sh HEED_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
heed=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail=0

# Starts heed with the given arguments, waits until FILE has at least 3 lines, sends SIG, and
# checks the exit code. Leaves the log in $work/NAME.log.
interrupt() {
  local name=$1 sig=$2 file=$3 code=$4
  shift 4
  "$heed" "$@" >"$work/$name.log" 2>&1 &
  local pid=$! waited=0
  while [ "$( (wc -l <"$file") 2>/dev/null || echo 0)" -lt 3 ] && [ $waited -lt 600 ]; do
    kill -0 $pid 2>/dev/null || break
    sleep 0.1
    waited=$((waited + 1))
  done
  kill -s "$sig" $pid 2>/dev/null
  wait $pid
  local rc=$?
  if [ $rc -ne "$code" ]; then
    echo "FAIL: $name: SIG$sig gave exit $rc, expected $code"
    tail -n 5 "$work/$name.log"
    fail=1
  else
    echo "ok: $name: SIG$sig -> exit $rc"
  fi
}

# Every line of a JSON-lines file is whole JSON.
whole_jsonl() {
  python3 -c '
import json, sys
for n, line in enumerate(open(sys.argv[1]), 1):
    json.loads(line)
' "$1" || { echo "FAIL: $1 is not whole JSON lines"; fail=1; }
}
whole_json() {
  python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1" ||
      { echo "FAIL: $1 is missing or not whole JSON"; fail=1; }
}

"$heed" make-sequence "$work/seq" --duration 60 --fps 15 >/dev/null || exit 1
# A scenario long enough to be interrupted, without its expectations: a run stopped after a few
# frames may not meet them (the walker not yet in view), and a replay's exit 1 would then say
# nothing about whether the recording replays.
sed -e 's/^duration_s:.*/duration_s: 60/' -e '/^seeds:/d' -e '/^expect:/,$d' \
    "$src/scenes/walker_by.yaml" >"$work/long.yaml"

interrupt run_hup HUP "$work/run_hup/outputs.jsonl" 129 \
    run "$work/long.yaml" --out "$work/run_hup" --record "$work/rec_hup" --quiet
whole_json "$work/run_hup/metrics.json"
whole_jsonl "$work/run_hup/outputs.jsonl"
"$heed" replay "$work/rec_hup" --out "$work/replay_hup" >/dev/null 2>&1 ||
    { echo "FAIL: the recording stopped by SIGHUP does not replay"; fail=1; }
whole_json "$work/replay_hup/metrics.json"

interrupt run_quit QUIT "$work/run_quit/outputs.jsonl" 131 \
    run "$work/long.yaml" --out "$work/run_quit" --quiet
whole_json "$work/run_quit/metrics.json"

interrupt replay_term TERM "$work/replay_term/outputs.jsonl" 143 \
    replay "$work/seq" --out "$work/replay_term"
whole_jsonl "$work/replay_term/outputs.jsonl"

interrupt live_int INT "$work/live_int/outputs.jsonl" 130 \
    live --camera "session:$work/seq" --out "$work/live_int"
whole_jsonl "$work/live_int/outputs.jsonl"

interrupt record_term TERM "$work/record_term/outputs.jsonl" 143 \
    record "$work/rec_term" --camera "session:$work/seq" --out "$work/record_term"
"$heed" replay "$work/rec_term" --out "$work/replay_rec_term" >/dev/null 2>&1 ||
    { echo "FAIL: the recording stopped by SIGTERM does not replay"; fail=1; }

[ $fail -eq 0 ] && echo "every signal ended its run with everything written"
exit $fail
