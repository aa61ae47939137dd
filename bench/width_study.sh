#!/bin/bash
# The flyer-width study of section 6.3 (Fig. 6.9): the 2D critical velocity of the 75 um
# Kapton flyer for W = 200, 300 and 600 um at spacing 5 um (d/dx = 15), and the 1D value
# (W infinite) at the same spacing. Each search bisects flyer.velocity_km_s to 0.05 km/s,
# criterion: the 1.3 mm pellet detonates by 0.35 us by the front rule (runs stop at
# detonation); W = 600, 300 and 200 um once more by the pressure rule.
#   bash bench/width_study.sh [IGNIS] [OUT]      (about three hours on 2 cores)
set -euo pipefail
IGNIS=${1:-build/ignis}
OUT=${2:-bench/out/width}
mkdir -p "$OUT"
common=(--tol 0.05 --jobs 1 --set reaction.stop_at_detonation=true --set output.snapshots=false)
"$IGNIS" sweep examples/1d/flyer_reactive.toml --critical flyer.velocity_km_s=1.5:3.5 "${common[@]}" \
  --set flyer.thickness_um=75 --set resolution.d_over_dx=15 --set pellet.length_mm=1.3 \
  --set time.end_us=0.35 --set gauges.positions_mm=[0.02,0.3,0.5] --out "$OUT/W_inf" > "$OUT/W_inf.log" 2>&1
# The speed rule (0.95 D_CJ over 0.1 mm); a search whose top does not detonate says so and
# the study goes on.
for spec in 600:1.8:3.4 300:2.2:3.8 200:2.5:5.0; do
  IFS=: read -r W lo hi <<< "$spec"
  "$IGNIS" sweep examples/2d/flyer_width.toml --critical flyer.velocity_km_s=$lo:$hi "${common[@]}" \
    --set flyer.width_um=$W --out "$OUT/W_$W" > "$OUT/W_$W.log" 2>&1 || tail -n 1 "$OUT/W_$W.log"
done
# The pressure rule for the narrow flyers: their detonations diverge from a source narrower
# than the pellet and run at 0.90-0.93 D_CJ, below the speed rule's 0.95, above P_CJ; the
# sustain must outlast the impact's decaying overdriven burn (bench/RESULTS.md, issue 10).
# W = 600 um runs with each particle's own work (sph.work_split = own): its bisection
# reaches 2.325 km/s, where the equal split fails (c^2 < 0 in the pellet released at its far
# face after breakout; bench/RESULTS.md).
for spec in 600:2.2:2.7:own 300:2.8:4.4:equal 200:2.5:5.0:equal; do
  IFS=: read -r W lo hi split <<< "$spec"
  "$IGNIS" sweep examples/2d/flyer_width.toml --critical flyer.velocity_km_s=$lo:$hi "${common[@]}" \
    --set flyer.width_um=$W --set reaction.front_pressure_fraction=1 --set reaction.front_sustain_mm=0.4 \
    --set sph.work_split=$split \
    --out "$OUT/W_${W}_pressure" > "$OUT/W_${W}_pressure.log" 2>&1 || tail -n 1 "$OUT/W_${W}_pressure.log"
done
for d in "$OUT"/W_*/; do
  if [ -f "$d/critical.json" ]; then echo "$(basename "$d"): $(cat "$d/critical.json")"; fi
done
