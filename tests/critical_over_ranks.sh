#!/usr/bin/env bash
# Issue 14, item 5: a critical-velocity search whose cases run on two MPI ranks each
# (ignis sweep --launcher "mpirun -np 2") finds the serial search's bracket, case for case:
# the same velocities bisected, the same outcomes, f_d as printed (6 decimals; the
# distributed run is the serial one to round-off, and a wrong halo moves f_d by 1e-3 or more).
set -euo pipefail
ignis=$1
deck=$2
out=$(mktemp -d /tmp/ignis_critical_ranks.XXXXXX)
trap 'rm -rf "$out"' EXIT
args=(--critical flyer.velocity_km_s=2:6 --tol 0.1 --check 2 --jobs 1)
"$ignis" sweep "$deck" "${args[@]}" --out "$out/serial" > /dev/null
"$ignis" sweep "$deck" "${args[@]}" --out "$out/ranks" \
  --launcher "mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2" > /dev/null
/usr/bin/python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
a = json.load(open(f"{out}/serial/critical.json"))
b = json.load(open(f"{out}/ranks/critical.json"))
for k in ("lo", "hi", "critical", "runs", "monotonic"):
    assert a[k] == b[k], f"{k}: serial {a[k]}, 2 ranks {b[k]}"
rows = lambda d: {r["flyer.velocity_km_s"]: r for r in csv.DictReader(open(f"{out}/{d}/sweep.csv"))}
ra, rb = rows("serial"), rows("ranks")
assert ra.keys() == rb.keys(), f"cases: {sorted(ra)} against {sorted(rb)}"
for v in ra:
    fa, fb = float(ra[v]["f_d"]), float(rb[v]["f_d"])
    # sweep.csv prints f_d to 6 decimals: equal there, up to one unit of the last
    assert abs(fa - fb) <= 1.5e-6 * max(1.0, abs(fa)), f"v = {v}: f_d {fa} serial, {fb} on 2 ranks"
    assert ra[v]["detonated"] == rb[v]["detonated"], f"v = {v}: outcomes differ"
print(f"critical velocity {a['critical']} km/s (bracket {a['lo']}..{a['hi']}, {a['runs']} runs) on 1 and 2 ranks")
PY
