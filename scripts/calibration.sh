#!/usr/bin/env bash
# The calibration benchmark (docs/discovery.md): N planted campaigns, each
# with every tyre mechanism, the rig's own 2 % loading loop (synth's
# default, a shape the hysteresis model does not have) and, by seed, a 0.7
# deg road-camber offset, an uneven plank (10 N rms) or nothing more; every
# experiment type but the drum. Each is fitted with the model that holds
# what was planted (mcswift, hysteresis and that artefact); then
# scripts/calibration.py pools z = (estimate - truth) / std per family.
#
# Usage: scripts/calibration.sh N OUT [MCSWIFT]   (MCSWIFT: build/app/mcswift)
set -euo pipefail
n=${1:?number of seeds}
out=${2:?output directory}
mcswift=${3:-build/app/mcswift}
mkdir -p "$out"
for s in $(seq 1 "$n"); do
  d="$out/s$s"
  case $((s % 3)) in
    0) artefact=(--artefact camber_offset); model=mcswift,hysteresis,camber_offset ;;
    1) artefact=(--artefact plank_unevenness); model=mcswift,hysteresis,plank_unevenness ;;
    2) artefact=(); model=mcswift,hysteresis ;;
  esac
  rm -rf "$d"
  "$mcswift" synth --effect mcswift "${artefact[@]}" --seed "$s" \
    --experiments static_load,rolling_radius,footprint,step,cleat_fixed_axle,relaxation --out "$d" >/dev/null 2>&1
  "$mcswift" fit "$d/campaign.yaml" --model "$model" --out "$d/f" >/dev/null 2>&1 || echo "seed $s: fit failed" >&2
done
python3 "$(dirname "$0")/calibration.py" "$out"/s*
