#!/bin/bash
# Section 6.1.1 (75 x 200 um flyer with strength at 3.8 km/s on a 1000 x 1200 um HNS-IV
# pellet, half domain, to 0.2 us, d/dx = 30: 2.5 um) in the five modes of resolution.mode,
# then tools/artefacts.py of each against (a) at 0.1 and 0.2 us.
#   bench/s611_modes.sh [modes...]     (default: standard uniform zoned grid ahead)
# Runs go to bench/out/s611_<mode>; IGNIS overrides the binary.
set -e
cd "$(dirname "$0")/.."
IGNIS=${IGNIS:-build/ignis}
DECK=examples/2d/flyer_variable_resolution_ref.toml
modes=${*:-standard uniform zoned grid ahead}
for m in $modes; do
  sets=(--set resolution.mode=$m)
  case $m in
    uniform|grid) sets+=(--set resolution.regularise_every=200) ;;  # the report's interval (b)
    ahead) sets+=(--set resolution.regularise_every=50) ;;
  esac
  "$IGNIS" run "$DECK" --overwrite --out bench/out/s611_$m "${sets[@]}" > bench/out/s611_$m.out 2>&1 || echo "$m: exit $?"
done
for m in $modes; do
  [ "$m" = standard ] && continue
  for t in 0.1 0.2; do
    echo "== $m at $t us"
    /usr/bin/python3 tools/artefacts.py bench/out/s611_$m bench/out/s611_standard --time $t || true
  done
done
