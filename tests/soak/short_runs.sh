#!/usr/bin/env bash
# Many short scenario runs of the heed binary (README.md, "Soak"): run K plays scenario
# K mod N of scenes/ (sorted), cut to DURATION_S seconds and without its expectations, at seed
# K, and must end as a run ends: exit 0 (or 1, an expectation failing, which cannot happen
# without expectations but is a run's normal end), with metrics.json whole JSON. Anything else
# (exit 2 or 3, a signal, a sanitizer report, a missing or broken metrics.json) is a failure;
# the first few are listed, with their logs.
# Usage: short_runs.sh HEED RUNS WORK_DIR [DURATION_S] [FIRST_RUN]
# FIRST_RUN (default 0) continues a series: runs FIRST_RUN to FIRST_RUN + RUNS - 1.
set -uo pipefail
heed=$1
runs=$2
work=$3
duration=${4:-2}
first=${5:-0}
root="$(dirname "$(readlink -f "$0")")/../.."
mkdir -p "$work"
mapfile -t scenes < <(ls "$root"/scenes/*.yaml | sort)
failures=0
start=$(date +%s)
for ((k = first; k < first + runs; k++)); do
  scene=${scenes[$((k % ${#scenes[@]}))]}
  name=$(basename "$scene" .yaml)
  dir="$work/run_$k"
  rm -rf "$dir"
  mkdir -p "$dir"
  # The scenario cut short: duration_s replaced, one seed (the run's) instead of the list, and no
  # expectations (their intervals may lie beyond the new end, which the parser refuses).
  sed -e "s/^duration_s:.*/duration_s: $duration/" -e '/^seeds:/d' \
      -e '/^expect:/,/^[^ ]/{/^expect:/d;/^ /d}' "$scene" >"$dir/$name.yaml"
  "$heed" run "$dir/$name.yaml" --seed "$k" --out "$dir/out" --quiet >"$dir/log" 2>&1
  rc=$?
  ok=1
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then ok=0; fi
  if grep -q "ERROR: AddressSanitizer\|runtime error:" "$dir/log"; then ok=0; fi
  if ! python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$dir/out/metrics.json" \
      2>/dev/null; then
    ok=0
  fi
  if [ "$ok" -eq 1 ]; then
    rm -rf "$dir"
  else
    failures=$((failures + 1))
    if [ "$failures" -le 5 ]; then
      echo "FAIL: run $k ($name, seed $k): exit $rc; log $dir/log"
      tail -n 5 "$dir/log"
    fi
  fi
  # A line every 50 runs, so that a series stopped early still says how far it got.
  if [ $(((k + 1 - first) % 50)) -eq 0 ]; then
    echo "short runs: $((k + 1 - first)) of $runs in $(($(date +%s) - start)) s wall: $failures failures"
  fi
done
echo "short runs: $runs runs (from run $first) of ${duration} s over ${#scenes[@]} scenarios in $(($(date +%s) - start)) s wall: $failures failures"
[ "$failures" -eq 0 ]
