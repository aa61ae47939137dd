#!/bin/bash
# The 2D and 3D benchmarks of bench/RESULTS.md, one section per argument (default: all):
#   sedov       SPH-EXA's Sedov set-up, 50^3, on 1 and 2 threads
#   throughput  2D/3D flyer scenes, step pieces, 1 and 2 threads; neighbours with graded h
#   sod         2D Sod: L1 error and wall time against particle count
#   solution    time to solution of section 6.2's reference scene (210,000 particles)
#   fields      section 6.1.1 at 3.8 km/s to 0.2 us, Figs. 6.2a/6.3a, its stability figures
#   stability3d the 3D W = 600 um case to 0.1 us (stability figures, Fig. 6.11 slices)
#   bash bench/nd_studies.sh [section...]     (BUILD=build, OUT=bench/out/nd)
set -euo pipefail
BUILD=${BUILD:-build}
OUT=${OUT:-bench/out/nd}
PY=/usr/bin/python3
mkdir -p "$OUT"
sections=("$@")
[ ${#sections[@]} -eq 0 ] && sections=(sedov throughput sod solution fields stability3d)
figures() {  # the run's stability and cost figures from its summary.json
  $PY - "$1/summary.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
p = s.get("pairing", {})
print(f"exit {s['exit']}; {s['particles']['initial']} particles, {s['steps']} steps, "
      f"{s['wall_s']:.1f} s wall, {s['particle_steps_per_s']:.3g} particle-steps/s, "
      f"{s['neighbours_mean']:.1f} neighbours; closest pair {p.get('min_over_dx', float('nan')):.3f} dx "
      f"at {p.get('t_us', float('nan')):.4f} us; drift momentum {s['drift']['momentum']:.1e}, "
      f"energy {s['drift']['energy']:.1e}; max F {s['max_F']}")
PYEOF
}
for s in "${sections[@]}"; do
  case $s in
    sedov)
      "$BUILD/bench/bench_sedov_3d" 50 1 | tee "$OUT/sedov_1.md"
      "$BUILD/bench/bench_sedov_3d" 50 2 | tail -n 1 | tee "$OUT/sedov_2.md" ;;
    throughput)
      "$BUILD/bench/bench_throughput_nd" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
        2>/dev/null | grep -E "median|Benchmark" | tee "$OUT/throughput.txt" ;;
    sod)
      "$BUILD/bench/bench_sod_2d" 1 | tee "$OUT/sod_2d.md" ;;
    solution)
      "$BUILD/ignis" run --overwrite examples/2d/flyer_variable_domain_ref.toml --set output.snapshots=false \
        --out "$OUT/ref_6_2" | tee "$OUT/ref_6_2.txt"
      figures "$OUT/ref_6_2" | tee -a "$OUT/ref_6_2.txt" ;;
    fields)
      "$BUILD/ignis" run --overwrite examples/2d/flyer_variable_resolution_ref.toml --out "$OUT/ref_6_1" | tee "$OUT/ref_6_1.txt"
      figures "$OUT/ref_6_1" | tee -a "$OUT/ref_6_1.txt"
      $PY tools/plot_fields.py "$OUT/ref_6_1" --field pressure --time 0.1 --mirror --out bench/fig_6_2a.png
      $PY tools/plot_fields.py "$OUT/ref_6_1" --field burn_fraction --time 0.2 --mirror --out bench/fig_6_3a.png ;;
    stability3d)
      "$BUILD/ignis" run --overwrite examples/3d/flyer_3d.toml --set flyer.width_um=600 --set output.snapshot_interval_us=0.05 \
        --out "$OUT/3d_w600" | tee "$OUT/3d_w600.txt"
      figures "$OUT/3d_w600" | tee -a "$OUT/3d_w600.txt"
      $PY tools/plot_fields.py "$OUT/3d_w600" --field pressure --time 0.05 --mirror --out bench/fig_6_11b.png
      $PY tools/plot_fields.py "$OUT/3d_w600" --field burn_fraction --time 0.1 --mirror --out bench/fig_6_11f.png ;;
    *) echo "unknown section $s" >&2; exit 2 ;;
  esac
done
