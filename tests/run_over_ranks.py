#!/usr/bin/env python3
"""Issue 14, item 5: `ignis run` of a 2D reactive flyer with strength (symmetry plane,
snapshots) serially and under mpirun -np 2 gives the same run directory: the gauges (all
three tables) to 1e-9 of their peak, every figure of summary.json (counts, steps and
outcomes exactly; burn, front and pairing to 1e-9; the drifts below 1e-12, round-off of
the totals), and every snapshot's datasets particle by particle (by id) to 1e-9 of each
field's scale. The distributed run sums in other orders (round-off, 1e-15 measured); a halo
short of one particle moves the gauges by 1e-3.

With a moving domain (tests/decks/open_domain_2d.toml) the ledger of summary.json, and
domain.csv to 1e-9 of each column's scale, agree too.

With --expect-split, the serial run must have split disturbed particles coarser than their
leaf (mode ahead's split_by_cube, whose children's ids must not depend on the ranks).

  run_over_ranks.py IGNIS DECK [--expect-split] [KEY=VALUE ...]   (the settings after the test's own)
"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ignis, deck = sys.argv[1], sys.argv[2]
expect_split = "--expect-split" in sys.argv[3:]
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", "2"]
# The burn's smoothing on: it reads the other ranks' burnt F through the halo.
SETS = ["output.snapshots=true", "output.snapshot_interval_us=0.02", "time.end_us=0.08",
        "flyer.strength=kapton_dupont", "reaction.stop_at_detonation=false", "reaction.smoothing=true"] + [
            x for x in sys.argv[3:] if x != "--expect-split"]

out = tempfile.mkdtemp(prefix="ignis_run_ranks.")


def run(prefix, name):
    cmd = prefix + [ignis, "run", deck, "--out", os.path.join(out, name)]
    for s in SETS:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return os.path.join(out, name)


a, b = run([], "serial"), run(MPIRUN, "ranks")
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


for table in ("gauges.csv", "gauges_max.csv", "gauges_F.csv"):
    x = np.loadtxt(f"{a}/{table}", delimiter=",", skiprows=1)
    y = np.loadtxt(f"{b}/{table}", delimiter=",", skiprows=1)
    check(x.shape == y.shape, f"{table}: shapes {x.shape} and {y.shape}")
    if x.shape == y.shape:
        peak = np.nanmax(np.abs(x[:, 1:]))
        err = np.nanmax(np.abs(x - y))
        check(err <= 1e-9 * peak, f"{table}: differs by {err:.3e} (peak {peak:.4g})")
        check(np.array_equal(np.isnan(x), np.isnan(y)), f"{table}: NaN samples differ")

sa, sb = json.load(open(f"{a}/summary.json")), json.load(open(f"{b}/summary.json"))
check(sb["parallel"]["ranks"] == 2 and "parallel" not in sa, "the parallel figures")
# Not the run's physics: its wall time and speed, how it was split, the share of particles
# skipped at rest (a halo particle is never known to be at rest, and a migration forgets
# what was), and the last evaluation's mean neighbour count, which is over the particles
# not skipped.
skip = {"wall_s", "particle_steps_per_s", "parallel", "rest_skipped_fraction", "drift", "neighbours_mean"}
# Counts of work that round-off may move by one: a particle's I&G sub-step count is an
# integer set by a threshold. A few sub-steps in ~1e5 reacting particle-steps (measured
# 1.3e-5 with mode grid, whose h field agrees to its solver's tolerance); a step's largest
# count, one in ~100 steps.
loose = {".reaction.substeps.mean": 1e-4, ".reaction.substeps.mean_of_step_max": 1e-2}


def compare(x, y, path):
    if isinstance(x, dict):
        extra = sorted((set(x) ^ set(y)) - (skip if path == "" else set()))
        check(not extra, f"{path}: keys {extra}")
        for k in x:
            if k in y and not (path == "" and k in skip):
                compare(x[k], y[k], f"{path}.{k}")
    elif isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
        for k, (u, v) in enumerate(zip(x, y)):
            compare(u, v, f"{path}[{k}]")
    elif isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool) and (
            isinstance(x, float) or isinstance(y, float)):  # 710 and 710.0000000000002
        check(abs(x - y) <= loose.get(path, 1e-9) * max(1.0, abs(x)), f"{path}: {x!r} against {y!r}")
    else:
        check(x == y, f"{path}: {x!r} against {y!r}")


compare(sa, sb, "")
for k in ("mass", "momentum", "energy"):
    check(abs(sa["drift"][k] - sb["drift"][k]) <= 1e-12, f"drift.{k}: {sa['drift'][k]} against {sb['drift'][k]}")

if os.path.exists(f"{a}/domain.csv"):
    x = np.loadtxt(f"{a}/domain.csv", delimiter=",", skiprows=1)
    y = np.loadtxt(f"{b}/domain.csv", delimiter=",", skiprows=1)
    check(x.shape == y.shape, f"domain.csv: shapes {x.shape} and {y.shape}")
    if x.shape == y.shape:
        scale = np.maximum(1.0, np.nanmax(np.abs(x), axis=0))
        err = np.nanmax(np.abs(x - y) / scale)
        check(err <= 1e-9, f"domain.csv: differs by {err:.3e} of a column's scale")
    check(sa["open_domain"]["releases"] > 0 and sa["open_domain"]["cuts"] > 0,
          "the moving domain neither released nor removed: the test sees neither")

if expect_split:
    import re
    splits = [int(n) for n in re.findall(r"\((\d+) split\)", open(f"{a}/log.txt").read())]
    check(sum(splits) > 0, "no particle was split: the test sees no split")

files = sorted(f for f in os.listdir(f"{a}/snapshots") if f.endswith(".h5"))
check(files == sorted(f for f in os.listdir(f"{b}/snapshots") if f.endswith(".h5")), "snapshot files")
for f in files:
    with h5py.File(f"{a}/snapshots/{f}") as x, h5py.File(f"{b}/snapshots/{f}") as y:
        check(sorted(x.keys()) == sorted(y.keys()), f"{f}: datasets")
        ix, iy = np.argsort(x["id"][:]), np.argsort(y["id"][:])
        check(np.array_equal(x["id"][:][ix], y["id"][:][iy]), f"{f}: ids")
        for k in x.keys():
            u, v = x[k][:][ix], y[k][:][iy]
            if k == "connectivity":
                continue
            scale = max(1.0, float(np.nanmax(np.abs(u)))) if u.size else 1.0
            err = float(np.nanmax(np.abs(u - v))) if u.size else 0.0
            check(err <= 1e-9 * scale, f"{f}/{k}: differs by {err:.3e} (scale {scale:.3g})")

subprocess.run(["rm", "-rf", out])
if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"{len(files)} snapshots, the gauges and summary.json of 1 and 2 ranks agree")
