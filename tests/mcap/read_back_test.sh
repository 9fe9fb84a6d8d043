#!/usr/bin/env bash
# Writes MCAP files with `heed export-mcap` and reads every one back with @mcap/core
# (reader/read_back.mjs): a synthetic session with stored disparity, one without (depth from the
# tracker's matcher) with the tracker's outputs, and a simulator run with ground truth, exported
# twice to show the bytes repeat. Fails, never skips, when Node.js or the reader is missing.
#   read_back_test.sh HEED SOURCE_DIR WORK_DIR
set -euo pipefail
heed=$1
reader="$2/tests/mcap/reader"
work=$3

if ! command -v node >/dev/null; then
  echo "FAIL: node not found (tools/setup.sh installs Debian's nodejs)" >&2
  exit 1
fi
if [ ! -f "$reader/node_modules/@mcap/core/package.json" ] ||
   [ ! -f "$reader/node_modules/@foxglove/wasm-zstd/package.json" ]; then
  echo "FAIL: $reader/node_modules lacks @mcap/core or @foxglove/wasm-zstd (run tools/setup.sh)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
frames() { wc -l < "$1/frames.jsonl" | tr -d ' '; }
read_back() { node "$reader/read_back.mjs" "$1" "$2"; }

echo "== a synthetic session with disparity, no tracker outputs"
"$heed" make-sequence "$work/seq_disp" --duration 1 --disparity
"$heed" export-mcap "$work/seq_disp" "$work/seq_disp.mcap"
read_back "$work/seq_disp.mcap" \
  "{\"frames\": $(frames "$work/seq_disp"), \"right\": true, \"depth\": true, \"ground_truth\": true}"

echo "== a synthetic session with the tracker's outputs (depth from the stereo matcher)"
"$heed" make-sequence "$work/seq" --duration 4  # the heed profile grants interest after 0.5 s of evidence
"$heed" replay "$work/seq" --out "$work/seq_track" >/dev/null
"$heed" export-mcap "$work/seq" "$work/seq.mcap" --run "$work/seq_track"
read_back "$work/seq.mcap" \
  "{\"frames\": $(frames "$work/seq"), \"right\": true, \"depth\": true, \"outputs\": true, \"ground_truth\": true, \"engaged\": true}"

echo "== a simulator run with ground truth (scenes/default.yaml, seed 1, its first 6 s)"
sed 's/^duration_s: 20$/duration_s: 6/' "$2/scenes/default.yaml" > "$work/default_6s.yaml"
grep -q '^duration_s: 6$' "$work/default_6s.yaml"
set +e
"$heed" run "$work/default_6s.yaml" --seed 1 --quiet --record "$work/rec" --out "$work/run" \
  --mcap "$work/run_live.mcap" >/dev/null
rc=$?
set -e
if [ $rc -ne 0 ] && [ $rc -ne 1 ]; then echo "FAIL: heed run exited $rc" >&2; exit 1; fi
"$heed" export-mcap "$work/rec" "$work/run.mcap" --run "$work/run"
"$heed" export-mcap "$work/rec" "$work/run_again.mcap" --run "$work/run" >/dev/null
cmp "$work/run.mcap" "$work/run_again.mcap"
echo "ok   the same export twice gives the same bytes"
read_back "$work/run.mcap" "{\"frames\": $(frames "$work/rec"), \"right\": true, \"depth\": true, \
\"outputs\": true, \"ground_truth\": true}"

echo "== the same run written while it ran (heed run --mcap)"
read_back "$work/run_live.mcap" "{\"frames\": $(frames "$work/rec"), \"right\": true, \"depth\": true, \
\"outputs\": true, \"ground_truth\": true}"
echo "== a replay written while it ran (heed replay --mcap)"
"$heed" replay "$work/seq" --out "$work/seq_track2" --mcap "$work/seq_replay.mcap" >/dev/null
read_back "$work/seq_replay.mcap" \
  "{\"frames\": $(frames "$work/seq"), \"right\": true, \"depth\": true, \"outputs\": true, \"ground_truth\": false, \"engaged\": true}"

echo "== bad input exits 2 and says why"
set +e
msg=$("$heed" export-mcap "$work/rec" "$work/bad.mcap" --run "$work/seq_track" 2>&1)
rc=$?
set -e
if [ $rc -ne 2 ] || [[ "$msg" != *"not a run of this session"* ]]; then
  echo "FAIL: a run of another session: exit $rc, '$msg'" >&2
  exit 1
fi
echo "ok   a run of another session: exit 2 ($msg)"
set +e
msg=$("$heed" export-mcap "$work/run" "$work/bad.mcap" 2>&1)
rc=$?
set -e
if [ $rc -ne 2 ] || [[ "$msg" != *"without a session"* ]] || [ -e "$work/bad.mcap" ]; then
  echo "FAIL: a run folder given as the session: exit $rc, '$msg'" >&2
  exit 1
fi
echo "ok   a run folder given as the session: exit 2 ($msg)"
