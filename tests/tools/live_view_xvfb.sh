#!/bin/sh
# The live view in a real X server (Xvfb): `heed replay --view` streams every frame to heed-view,
# which opens its window with OpenCV's highgui and shows every frame heed sent (heed drops the
# frames the viewer has not taken yet, never waiting for it), then both exit cleanly.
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
# heed never waits for the viewer: frames it has not taken yet are dropped. Every frame is
# either sent or dropped, and heed-view shows every frame sent.
counts=$(sed -n 's/^heed: view: \([0-9]*\) frames sent, \([0-9]*\) dropped.*/\1 \2/p' "$dir/log")
sent=${counts% *}
dropped=${counts#* }
if [ -z "$counts" ] || [ $((sent + dropped)) -ne 20 ] || [ "$sent" -lt 1 ]; then
  cat "$dir/log"
  echo "expected heed to report 20 frames sent or dropped, at least one sent"
  exit 1
fi
if ! grep -q "heed-view: showed $sent frames" "$dir/log"; then
  cat "$dir/log"
  echo "expected heed-view to show the $sent frames heed sent"
  exit 1
fi
if grep -q "view window closed" "$dir/log"; then
  cat "$dir/log"
  echo "the viewer went away before the end of the stream"
  exit 1
fi
echo "heed-view showed the $sent frames heed sent under Xvfb ($dropped of 20 dropped)"
