#!/bin/bash
# Issue 13: the open boundaries on hard cases, coarse so that it runs in a minute or two.
# Each case prints its exit, the ledger's closure and warnings. Those named _refused or
# _stops end with their reason (a lead inside the buffer, an outflow plane within two
# buffers of the front, a shock that reaches the held inflow buffer); the others end ok with
# closures at round-off.
#   bash bench/domain_stress.sh [BUILD_DIR]
set -u
cd "$(dirname "$0")/.."
ignis=${1:-build}/ignis
work=$(mktemp -d /tmp/ignis_domain_stress.XXXXXX)
trap 'rm -rf "$work"' EXIT
d2=examples/2d/flyer_variable_domain_ref.toml
d3=examples/3d/flyer_3d.toml
d1=examples/1d/flyer_reactive.toml
case_() {
  local name=$1 deck=$2; shift 2
  "$ignis" run "$deck" --out "$work/$name" --set output.snapshots=false "$@" > /dev/null 2>&1
  /usr/bin/python3 - "$work/$name" "$name" <<'PY'
import json, sys, re
d, name = sys.argv[1], sys.argv[2]
s = json.load(open(d + "/summary.json"))
c = s.get("open_domain", {}).get("closure", {"mass": 0, "momentum": 0, "energy": 0})
warn = [l.strip()[:90] for l in open(d + "/log.txt") if "warning" in l]
print(f"{name:46s} exit {s['exit'][:100]:12s} particles {s['particles']['initial']}->{s['particles']['final']} "
      f"closure m {c.get('mass', 0):.1e} p {c.get('momentum', 0):.1e} E {c.get('energy', 0):.1e} {warn[:1]}")
PY
}
coarse2=(--set resolution.d_over_dx=10 --set resolution.mode=standard)
case_ 2d_tracked_outflow_20um_behind_front_refused $d2 "${coarse2[@]}" --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=20
case_ 2d_tracked_outflow_70um_behind_front $d2 "${coarse2[@]}" --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=70
case_ 2d_prescribed_too_slow_stops $d2 "${coarse2[@]}" --set domain.inflow=prescribed --set domain.inflow_speed_km_s=3
case_ 2d_tracked_lead_one_h_refused $d2 "${coarse2[@]}" --set domain.inflow=tracked --set domain.lead_um=12
case_ 2d_tracked_threshold_1_stops $d2 "${coarse2[@]}" --set domain.inflow=tracked --set domain.front_threshold=1
case_ 2d_ahead_inflow_outflow $d2 --set resolution.d_over_dx=10 --set domain.inflow=tracked --set domain.outflow=behind_inflow
case_ 2d_zero_energy_pellet $d2 "${coarse2[@]}" --set domain.inflow=tracked --set pellet.initial_state=zero_energy --set domain.outflow=behind_inflow
case_ 1d_detonation_outflow_behind_front $d1 --set resolution.mode=standard --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=100
case_ 3d_quarter_tracked_outflow $d3 --set resolution.d_over_dx=3 --set time.end_us=0.15 --set resolution.mode=standard --set domain.inflow=tracked --set domain.outflow=behind_inflow
