#!/usr/bin/env bash
# The command line as a new user meets it, without running a scenario: heed new writes a
# scenario heed check accepts (plan view drawn), a bad scenario is exit 2 naming file and line,
# a mistyped subcommand or flag is named with the nearest names, --seed out of range is exit 2,
# missing webcams are said before any calibration is asked for, make-sequence names its flags,
# and each input that once crashed, hung or failed late is exit 2 naming file, line and key.
# Usage: cli_test.sh HEED_BINARY WORK_DIR
set -uo pipefail
heed=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail=0

# expect NAME CODE PATTERN ARGS...: heed ARGS exits with CODE and its output matches PATTERN
# (a grep -E expression).
expect() {
  local name=$1 code=$2 pattern=$3
  shift 3
  "$heed" "$@" >"$work/$name.log" 2>&1
  local rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL $name: heed $* exited $rc, expected $code"; sed 's/^/  | /' "$work/$name.log"
    fail=1
  elif ! grep -Eq -- "$pattern" "$work/$name.log"; then
    echo "FAIL $name: output lacks /$pattern/"; sed 's/^/  | /' "$work/$name.log"
    fail=1
  else
    echo "ok   $name"
  fi
}

expect new 0 "wrote $work/visit.yaml" new "$work/visit.yaml"
expect new_again 2 "exists; give --force" new "$work/visit.yaml"
expect check 0 "visit.yaml: ok, \"visit\"" check "$work/visit.yaml" --plan "$work/plan.png"
if [ ! -s "$work/plan.png" ] || [ "$(head -c 4 "$work/plan.png" | od -An -c | tr -d ' ')" != "211PNG" ]; then
  echo "FAIL check: no plan view PNG at $work/plan.png"; fail=1
fi
printf 'name: bad\nduration_s: 5\nroom: {size_m: [8, 6, 2.8], flor: carpet}\n' >"$work/bad.yaml"
expect check_bad 2 "bad.yaml:3:[0-9]+: room.flor" check "$work/bad.yaml" --no-plan

expect subcommand 2 "unknown subcommand 'runn'; did you mean 'run'\?" runn "$work/visit.yaml"
expect subcommand_far 2 "unknown subcommand 'xyzzy' \(heed --help" xyzzy
expect flag 2 "heed run: unknown flag '--sed'; did you mean '--seed'\?" run "$work/visit.yaml" --sed 2
expect flag_value 2 "unknown flag '--vide'; did you mean '--video'\?" run x.yaml --vide
expect batch_flag 2 "heed batch: unknown flag '--seed'; did you mean '--seeds'" batch "$work" --seed 1
expect seed_negative 2 "--seed: expected an integer in \[0, 1000000000000000\], got '-1'" \
  run "$work/visit.yaml" --seed -1 --out "$work/run"
expect seed_large 2 "--seed: expected an integer in \[0, 1000000000000000\], got '1e16'" \
  run "$work/visit.yaml" --seed 1e16 --out "$work/run"
expect seeds_batch 2 "--seeds: expected an integer in \[0, 1000000000000000\], got '-3'" \
  batch "$work/visit.yaml" --seeds 1 -3 --out "$work/batch"
expect seq_seed 2 "--seed: expected an integer in \[0, 4294967295\], got '-1'" \
  make-sequence "$work/seq" --seed -1
expect seq_duration 2 "^heed: --duration 700: expected seconds in \(0, 600\]" \
  make-sequence "$work/seq" --duration 700
expect seq_fps 2 "^heed: --fps 0.5: expected a frame rate" make-sequence "$work/seq" --fps 0.5
expect uvc_missing 2 "--camera uvc:99,98: no such camera: 99 \(/dev/video99\), 98 \(/dev/video98\)" \
  live --camera uvc:99,98
expect uvc_calibration 2 "--camera uvc:/dev/null,/dev/zero: webcams need --calibration FILE" \
  live --camera uvc:/dev/null,/dev/zero
expect calibrate_missing 2 "--camera uvc-sbs:97: no such camera: 97 \(/dev/video97\)" \
  calibrate --camera uvc-sbs:97 --out "$work/cal.yml"
# Inputs that once crashed, hung or failed late (tests/data/repro, tests/hardware/data/repro):
# exit 2 naming file, line and key, through the command line.
repro=$(dirname "$(readlink -f "$0")")/../data/repro
hw_repro=$(dirname "$(readlink -f "$0")")/../hardware/data/repro
# heed check on a scenario of tests/data/repro; heed live on a calibration of
# tests/hardware/data/repro.
expect_check() { expect "$1" 2 "$2" check "$repro/$3" --no-plan; }
expect_calibration() {
  expect "$1" 2 "$2" live --camera uvc:/dev/null,/dev/zero --calibration "$hw_repro/$3"
}
expect_check repro_width "scenario-ub-width.yaml:1:26: rig.camera.width_px: expected an integer" \
  scenario-ub-width.yaml
expect_check repro_id "scenario-ub-id.yaml:2:10: people\[0\].id: expected an integer >= 1, got '1e10'" \
  scenario-ub-id.yaml
expect_check repro_face_seed "scenario-ub-faceseed.yaml:2:36: people\[0\].character.face_seed" \
  scenario-ub-faceseed.yaml
expect_check repro_max_heads "scenario-ub-maxheads.yaml:1:22: tracker.max_heads: expected an integer" \
  scenario-ub-maxheads.yaml
expect_check repro_far "far-person.yaml:27:49: props\[1\].position_m: expected a position inside" \
  scenario-ub-sim-far-person.yaml
expect_check repro_box "negative-box.yaml:26:52: props\[0\].size_m\[0\]: expected a positive size" \
  scenario-late-error-negative-box.yaml
expect_check repro_ball "negative-ball.yaml:29:27: distractors\[0\].size_m\[0\]: expected a positive" \
  scenario-late-error-negative-ball.yaml
expect_calibration repro_xml "stereo-opencv-xml-segv.xml:1: not valid XML" \
  stereo-opencv-xml-segv.xml
expect_calibration repro_nul_1 "stereo-opencv-yaml-hang-1.yml:2: a NUL byte" \
  stereo-opencv-yaml-hang-1.yml
expect_calibration repro_nul_2 "stereo-opencv-yaml-hang-2.yml:4: a NUL byte" \
  stereo-opencv-yaml-hang-2.yml
expect_calibration repro_huge "stereo-yaml-huge-matrix.yml:5: key 'M1': rows: expected an integer in \[1, 16\]" \
  stereo-yaml-huge-matrix.yml
expect_calibration repro_length "stereo-yaml-length-error.yml:9: a NUL byte" \
  stereo-yaml-length-error.yml
expect_calibration repro_list "stereo-yaml-root-is-a-list.yml: the top level must be a map" \
  stereo-yaml-root-is-a-list.yml

[ -e "$work/run/metrics.json" ] && { echo "FAIL: a refused run wrote outputs"; fail=1; }
exit $fail
