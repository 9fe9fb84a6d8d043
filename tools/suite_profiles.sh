#!/usr/bin/env bash
# tools/suite_profiles.sh BUILD OUT: every scene of scenes/ at its seeds under both profiles,
# `heed run SCENE --tracker seed|heed --threads 1 --quiet`, into OUT/seed/NAME and
# OUT/heed/NAME (NAME/seed_N/metrics.json), one run at a time (two with JOBS=2), then the
# table of tracker/README.md "The seed and heed profiles over the whole suite, five seeds"
# (tools/suite_table.py OUT/seed OUT/heed). A run whose expectations fail exits 1; that is
# counted in the table, not an error here. The heed profile's folders are those of
# `ctest -R '^scenario\.'` (build/scenario-out), the same bytes.
# SEEDS="11 12 13 14 15": each scene at those seeds instead of its own (`heed run --seed N`,
# into OUT/PROFILE/NAME/seed_N): the same scenes with other sensor noise and textures, a check
# that a change helps beyond the five seeds it was measured on.
set -u
build=${1:?usage: tools/suite_profiles.sh BUILD OUT}
out=${2:?usage: tools/suite_profiles.sh BUILD OUT}
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${JOBS:-1}
profiles=${PROFILES:-seed heed}  # PROFILES=seed: only the seed profile
seeds=${SEEDS:-}
export LP_NUM_THREADS=0
mkdir -p "$out"
for profile in $profiles; do
  for scene in "$root"/scenes/*.yaml; do
    name=$(basename "$scene" .yaml)
    echo "$profile $name"
    if [ -z "$seeds" ]; then
      "$build/tools/heed" run "$scene" --tracker "$profile" --out "$out/$profile/$name" --quiet \
        --threads 1 >"$out/$profile.$name.log" 2>&1 &
      while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
      continue
    fi
    for seed in $seeds; do
      "$build/tools/heed" run "$scene" --tracker "$profile" --seed "$seed" --quiet --threads 1 \
        --out "$out/$profile/$name/seed_$seed" >"$out/$profile.$name.$seed.log" 2>&1 &
      while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
    done
  done
  wait
done
if [ -d "$out/seed" ] && [ -d "$out/heed" ]; then
  python3 "$root/tools/suite_table.py" "$out/seed" "$out/heed"
fi
