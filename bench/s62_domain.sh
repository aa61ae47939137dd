#!/bin/bash
# Issue 13, item 5: section 6.2's study of the moving domain. A 75 x 200 um Kapton flyer
# with strength at 3.7 km/s on a 1.3 x 2.0 mm HNS-IV pellet, 2.5 um spacing, half domain, to
# 0.4 us, standard SPH (the report's equal-mass particles): the reference, inflow only and
# inflow + outflow (0.8 mm behind the inflow boundary, the report's), each with the
# prescribed boundary (8 km/s from 50 um ahead: faster than any front of this run) and the
# tracked one (ignis's), and the outflow tracked 0.4 and 0.25 mm behind the front. Run one after the other on an idle machine; the wall times are
# compared within this one run. Then tools/domain_profiles.py draws the figures.
#   bash bench/s62_domain.sh [OUT]     (OUT: bench/out/s62)
set -e
cd "$(dirname "$0")/.."
IGNIS=${IGNIS:-./build/ignis}
OUT=${1:-bench/out/s62}
DECK=examples/2d/flyer_variable_domain_ref.toml
mkdir -p "$OUT"
run() {
  local tag=$1; shift
  if [ -f "$OUT/$tag/summary.json" ]; then echo "$tag: done already"; return; fi
  "$IGNIS" run $DECK --overwrite --out "$OUT/$tag" --set resolution.mode=standard "$@" > /dev/null || echo "$tag: failed"
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(sys.argv[2], s['wall_s'], s['particles'], s['exit'])" "$OUT/$tag/summary.json" "$tag"
}
prescribed=(--set domain.inflow=prescribed --set domain.inflow_speed_km_s=8 --set domain.lead_um=50)
run reference
run inflow_prescribed "${prescribed[@]}"
run inflow_tracked --set domain.inflow=tracked
run inout_prescribed "${prescribed[@]}" --set domain.outflow=behind_inflow
run inout_tracked --set domain.inflow=tracked --set domain.outflow=behind_inflow
# ignis's own: the outflow follows the front, 0.4 mm behind it
run inout_tracked_front400 --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=400
run inout_tracked_front250 --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=250
