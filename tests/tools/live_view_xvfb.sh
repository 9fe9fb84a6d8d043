#!/bin/sh
# The live view in a real X server (Xvfb): `heed replay --view` streams every frame to heed-view,
# which opens its window with OpenCV's highgui and shows them all, then both exit cleanly.
# Usage: live_view_xvfb.sh HEED_BINARY WORK_DIR
set -eu
heed=$1
dir=$2
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "xvfb-run missing: tools/setup.sh installs xvfb and xauth"
  exit 1
fi
rm -rf "$dir"
mkdir -p "$dir"
"$heed" make-sequence "$dir/seq" --duration 2 --fps 10 >/dev/null
if ! xvfb-run -a "$heed" replay "$dir/seq" --view --out "$dir/out" >"$dir/log" 2>&1; then
  cat "$dir/log"
  echo "heed replay --view failed under Xvfb"
  exit 1
fi
if ! grep -q "heed-view: showed 20 frames" "$dir/log"; then
  cat "$dir/log"
  echo "expected heed-view to report 20 frames shown"
  exit 1
fi
if grep -q "view window closed" "$dir/log"; then
  cat "$dir/log"
  echo "the viewer went away before the end of the stream"
  exit 1
fi
echo "heed-view showed all 20 frames under Xvfb"
