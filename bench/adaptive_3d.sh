#!/bin/bash
# Issue 12, item 10: section 6.4's 3D case (W = 600 um flyer at 2.5 km/s, quarter domain,
# examples/3d/flyer_3d.toml at d/dx = 4: 18.75 um, to 0.1 us, 2 threads), standard SPH
# beside mode ahead at the same finest spacing (base d/dx 1: 75 um), one after the other.
set -e
cd "$(dirname "$0")/.."
IGNIS=${IGNIS:-build/ignis}
for m in standard ahead; do
  "$IGNIS" run examples/3d/flyer_3d.toml --overwrite --out bench/out/s64_3d_$m --set flyer.width_um=600 \
    --set output.snapshot_interval_us=0.05 --set resolution.mode=$m > bench/out/s64_3d_$m.out 2>&1
  /usr/bin/python3 -c "
import json; d = json.load(open('bench/out/s64_3d_$m/summary.json'))
print('$m', 'wall %.1f s' % d['wall_s'], 'steps', d['steps'], 'particles', d['particles'],
      'particle-steps %.3e' % d['particle_steps'], 'L_run', d['L_run_mm'], 't_det', d['t_det_us'], d['exit'])"
  grep -E "gauge|reaction:" bench/out/s64_3d_$m.out
done
