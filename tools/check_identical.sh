#!/usr/bin/env bash
# Proves that a change left heed's behaviour alone: runs every scenario of scenes/ at every seed,
# a recording and its replay, a synthetic sequence (make-sequence) and its replay, and `live` /
# `record` on a session, with the given heed binary, and compares what they wrote byte for byte
# with a baseline produced the same way (from the code before the change).
#
#   tools/check_identical.sh [-j N] HEED WORK              # produce WORK/cmp (e.g. the baseline)
#   tools/check_identical.sh [-j N] HEED WORK BASELINE     # ... and compare with BASELINE/cmp
#
# Compared: outputs.jsonl, tracks.txt, gt.txt, timeline.jsonl, characters/*.glb, every file of the
# recorded sessions, each command's exit code, and metrics.json with its wall-clock `timing`
# removed (also from each `per_seed` entry and the summary over seeds). Not compared: report.html
# (shows the realtime factor).
# Exit 0 when identical, 1 with the differing files listed. A full run takes several minutes
# (70 simulated runs); -j sets how many scenarios run at once (default 2).
set -euo pipefail

jobs=2
if [[ "${1:-}" == "-j" ]]; then
  jobs=$2
  shift 2
fi
if [[ $# -lt 2 || $# -gt 3 ]]; then
  sed -n '2,15p' "$0" >&2
  exit 2
fi
heed=$(realpath "$1")
work=$(realpath -m "$2")
baseline=${3:+$(realpath "$3")}
root=$(cd "$(dirname "$0")/.." && pwd)
command -v jq >/dev/null || { echo "check_identical: needs jq (apt-get install jq)" >&2; exit 2; }
[[ -x "$heed" ]] || { echo "check_identical: $heed: not an executable" >&2; exit 2; }

rm -rf "$work"
mkdir -p "$work/out" "$work/cmp"
cd "$root"
# As the test suite renders: in the calling thread, with the shader cache in the work folder.
export LP_NUM_THREADS=0 MESA_SHADER_CACHE_DIR="$work/mesa-cache"

# Runs one command, keeping its exit code (expectations may fail: that is behaviour too).
run() {
  local name=$1
  shift
  local rc=0
  "$@" >"$work/out/$name.log" 2>&1 || rc=$?
  echo "$rc" >"$work/cmp/$name.rc"
}
export -f run
export work heed

# A recording with ground truth, and its replay (scored like the run).
run record_run "$heed" run scenes/default.yaml --seed 1 --quiet --out "$work/out/record_run" \
  --record "$work/out/rec"
run replay_rec "$heed" replay "$work/out/rec" --out "$work/out/replay_rec"
# A synthetic sequence and its replay (not scored: outputs.jsonl and tracks.txt).
run make_seq "$heed" make-sequence "$work/out/seq" --duration 4
run replay_seq "$heed" replay "$work/out/seq" --out "$work/out/replay_seq"
# The live loop on a session, with a frame limit, and record from a session camera.
run live_seq "$heed" live --camera "session:$work/out/seq" --frames 40 --out "$work/out/live_seq"
run record_seq "$heed" record "$work/out/rec_seq" --camera "session:$work/out/seq" --frames 30 \
  --out "$work/out/record_seq"

# Every scenario, every seed (a scenario with seeds: writes OUT/seed_N/ per seed).
ls scenes/*.yaml | xargs -P "$jobs" -I{} bash -c \
  'n=$(basename {} .yaml); run "scene_$n" "$heed" run {} --out "$work/out/scene_$n" --quiet'

# The compared tree: the files above, metrics without timing.
(
  cd "$work/out"
  find . -type f \( -name outputs.jsonl -o -name tracks.txt -o -name gt.txt -o \
    -name timeline.jsonl -o -name '*.glb' -o -path './rec/*' -o -path './rec_seq/*' -o \
    -path './seq/*' \) -print0 | while IFS= read -r -d '' f; do
    mkdir -p "$work/cmp/$(dirname "$f")"
    cp "$f" "$work/cmp/$f"
  done
  find . -type f -name metrics.json -print0 | while IFS= read -r -d '' f; do
    mkdir -p "$work/cmp/$(dirname "$f")"
    # A scenario with seeds also summarises each metric over them ("timing.wall_s": ...).
    jq 'del(.timing) | if has("per_seed") then .per_seed |= map(del(.timing)) else . end |
      walk(if type == "object" then with_entries(select(.key | startswith("timing.") | not))
           else . end)' "$f" >"$work/cmp/$f"
  done
)
# A session recorded from a session camera names its source folder: compare it without the path.
grep -rlZF "$work" "$work/cmp" | xargs -0 -r sed -i "s#$work#WORK#g"
echo "check_identical: $(find "$work/cmp" -type f | wc -l) files in $work/cmp"

if [[ -n "$baseline" ]]; then
  if diff -rq "$baseline/cmp" "$work/cmp"; then
    echo "check_identical: identical to $baseline"
  else
    echo "check_identical: DIFFERENT from $baseline (files above)" >&2
    exit 1
  fi
fi
