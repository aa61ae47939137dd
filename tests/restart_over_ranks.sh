#!/usr/bin/env bash
# A 2D run on 2 ranks stopped by SIGTERM to one of them mid-way and continued with `--restart` on 2 ranks
# gives files equal, byte for byte, to those of the same run never stopped (all but
# log.txt and summary.json, which hold wall times): each rank takes back its exact state
# from the checkpoint's particle files (its particles, workspace, split and halo plans, and
# a moving domain's reserve). The same checkpoint continued on 1 rank gives the gauges of
# the uninterrupted run to round-off (1e-9 of the peak; measured 1e-13), and a moving
# domain's ledger still closes (below 1e-12 of the impact's momentum and energy).
# Usage: restart_over_ranks.sh IGNIS_BINARY SOURCE_DIR [DECK [SNAPSHOT]]
#   DECK: examples/2d/flyer_width.toml; SNAPSHOT: the one after which the run is stopped (1)
set -euo pipefail
ignis=$1
deck=${3:-$2/examples/2d/flyer_width.toml}
snapshot=$(printf '%04d' "${4:-1}")
work=$(mktemp -d /tmp/ignis_restart_ranks.XXXXXX)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2)
sets=(--set resolution.d_over_dx=6 --set resolution.mode=standard --set time.end_us=0.3
      --set output.snapshot_interval_us=0.05 --set flyer.strength=kapton_dupont
      --set reaction.stop_at_detonation=false --set threads=1 --set output.checkpoint_interval_s=0)

"${mpirun[@]}" "$ignis" run "$deck" --out "$work/whole" "${sets[@]}" >/dev/null 2>&1

"${mpirun[@]}" "$ignis" run "$deck" --out "$work/cut" "${sets[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 30000); do  # up to 300 s on a loaded machine
  [ -f "$work/cut/snapshots/$snapshot.h5" ] && break
  sleep 0.01
done
# To one rank only (mpirun forwards a signal ~1 s late): every rank must stop with it.
pkill -TERM -o -P "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null && { echo "FAIL: the run ended before it was stopped"; exit 1; }
grep -q '"exit": "interrupted"' "$work/cut/summary.json" || { echo "FAIL: not an interrupted run"; exit 1; }
ls "$work/cut"/checkpoint-*.particles >/dev/null || { echo "FAIL: no particles file"; exit 1; }
echo "stopped at $(grep -o '"steps": [0-9]*' "$work/cut/summary.json" | head -1)"
cp -r "$work/cut" "$work/cut_one"

"${mpirun[@]}" "$ignis" run "$deck" --restart "$work/cut" "${sets[@]}" >/dev/null 2>&1
grep -q '"exit": "ok"' "$work/cut/summary.json" || { echo "FAIL: the restart did not end ok"; exit 1; }
bash "$(dirname "$0")/same_run_files.sh" "$work/whole" "$work/cut" 8 && echo "restart on 2 ranks: files equal to the uninterrupted run's"

"$ignis" run "$deck" --restart "$work/cut_one" "${sets[@]}" >/dev/null 2>&1
/usr/bin/python3 - "$work/whole" "$work/cut_one" <<'PY'
import json, sys
import numpy as np
whole, one = sys.argv[1], sys.argv[2]
s = json.load(open(f"{one}/summary.json"))
assert s["exit"] == "ok", f"the restart on 1 rank ended {s['exit']}"
x = np.loadtxt(f"{whole}/gauges.csv", delimiter=",", skiprows=1)
y = np.loadtxt(f"{one}/gauges.csv", delimiter=",", skiprows=1)
assert x.shape == y.shape, f"gauges: shapes {x.shape} and {y.shape}"
peak = np.nanmax(np.abs(x[:, 1:]))
err = np.nanmax(np.abs(x - y))
assert err <= 1e-9 * peak, f"gauges: the restart on 1 rank differs by {err:.3e} GPa (peak {peak:.4g})"
assert np.array_equal(np.isnan(x), np.isnan(y)), "gauges: NaN samples differ"
if "open_domain" in s:
    c = s["open_domain"]["closure"]
    assert max(abs(c["mass"]), abs(c["momentum"]), abs(c["energy"])) < 1e-12, f"the ledger does not close: {c}"
print(f"restart on 1 rank: gauges within {err:.1e} GPa of the uninterrupted run's")
PY
