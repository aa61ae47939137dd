#!/bin/bash
# Issue 13, item 6: the 1D critical velocities (both criteria, bench/critical_study.py: the
# same bisection brackets, 4 checks beside each) in the closed domain and with the tracked
# inflow boundary at the pellet's far end, standard SPH, for Table 5.1's five thicknesses at
# d/dx = ${RES:-20}. Run one after the other on an idle machine. Tables on stdout; JSON in
# bench/out/critical/<tag>.json.
set -e
cd "$(dirname "$0")/.."
res=${RES:-20}
/usr/bin/python3 bench/critical_study.py --res "$res" --tag "closed_r$res" --set resolution.mode=standard
/usr/bin/python3 bench/critical_study.py --res "$res" --tag "inflow_r$res" --set resolution.mode=standard \
  --set domain.inflow=tracked
