#!/bin/bash
# Issue 12, item 7: the 1D critical velocities (both criteria, bench/critical_study.py) in
# mode ahead (base d/dx = finest / 8) beside uniform runs at the finest spacing, for Table
# 5.1's five thicknesses; the finest d/dx per thickness below (the uniform 50 um search at
# 160 costs about an hour here). Tables on stdout; JSON in bench/out/critical/<tag>.json
# (TAG=suffix names a new round: a tag's searches resume).
set -e
cd "$(dirname "$0")/.."
finest=${FINEST:-"200:160 100:160 50:80 25:40 12.5:20"}
for pair in $finest; do
  d=${pair%%:*}
  r=${pair##*:}
  /usr/bin/python3 bench/critical_study.py --thickness "$d" --res "$r" --tag "uniform_d${d}_r$r${TAG:+_$TAG}" \
    --set resolution.mode=standard || echo "uniform d = $d: failed"
  /usr/bin/python3 bench/critical_study.py --thickness "$d" --res "$r" --tag "ahead_d${d}_r$r${TAG:+_$TAG}" \
    --set resolution.mode=ahead || echo "ahead d = $d: failed"
done
