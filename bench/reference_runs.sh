#!/usr/bin/env bash
# The high-resolution reference runs of the inert studies (section 3.1.1 of the report):
# SAD with alpha = lambda = 0.1, filtered after the shock when compared (--ref-filter-ns).
# d = 50 um at 2.2 km/s, d/dx = 1280; d = 25 um at 2.7 km/s, d/dx = 640 (1280 would take
# over an hour here). Output in bench/out/ (not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
IGNIS=${IGNIS:-./build/ignis}
mkdir -p bench/out
ref() {  # thickness velocity d_over_dx
  "$IGNIS" run --overwrite examples/1d/flyer_inert.toml --out "bench/out/ref_d$1_r$3_sad01" \
    --set flyer.thickness_um="$1" --set flyer.velocity_km_s="$2" --set resolution.d_over_dx="$3" \
    --set dissipation.mode=static --set dissipation.alpha=0.1 --set output.snapshots=false \
    --set gauges.interval_ns=0.25 > "bench/out/ref_d$1_r$3.log" 2>&1
}
ref 50 2.2 1280 &
ref 25 2.7 640 &
wait
