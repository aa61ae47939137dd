#!/usr/bin/env python3
"""Artefacts of a regularised (or otherwise modified) run against a reference run: the
issue-12 metrics of section 6.1.1.

  /usr/bin/python3 tools/artefacts.py TEST_DIR REF_DIR [--time T] [--cell C] [--json FILE]

- F error: the mass-weighted L1 of the burn fraction F, both runs deposited (mass-weighted
  F per cell) on one grid of cells C wide in the pellet's Lagrangian coordinates
  (initial_position), at the snapshot nearest T (default: the last), weighted by the
  reference's mass per cell.
- Shell index: the mean |F - F_ref| over cells whose depth lies within 2 h of the shock's
  depth at a regularisation time (times from TEST_DIR/log.txt, the shock's depth on the axis
  from REF_DIR/front.csv) over the mean elsewhere: about 1 means no shells.
- Burn-rate jumps: the total burn rate d(sum m F)/dt/M of the step after each regularisation
  over that of the step before (log.txt), beside the mean step-to-step change of the rate
  between regularisations: a jump well above that change is the remap's.
- The ledger: each regularisation's kinetic energy turned into heat (log.txt) and the run's
  conservation drift (summary.json).
"""
import argparse
import glob
import json
import os
import re
import sys

import h5py
import numpy as np


def snapshot(run, t):
    files = sorted(glob.glob(os.path.join(run, "snapshots", "*.h5")))
    if not files:
        sys.exit(f"artefacts: {run} has no snapshots")
    times = []
    for f in files:
        with h5py.File(f, "r") as h:
            times.append(float(h.attrs["time"][0]))
    k = len(files) - 1 if t is None else int(np.argmin(np.abs(np.array(times) - t)))
    with h5py.File(files[k], "r") as h:
        d = {name: h[name][...] for name in ("initial_position", "mass", "material", "burn_fraction",
                                               "smoothing_length")}
    d["time"] = times[k]
    return d


def deposit(s, cell, lo, shape):
    pellet = s["material"] == 1
    x0 = s["initial_position"][pellet]
    m = s["mass"][pellet]
    F = s["burn_fraction"][pellet]
    idx = np.floor((x0[:, :2] - lo) / cell).astype(int)
    ok = np.all((idx >= 0) & (idx < shape), axis=1)
    flat = idx[ok, 0] * shape[1] + idx[ok, 1]
    M = np.bincount(flat, weights=m[ok], minlength=shape[0] * shape[1])
    MF = np.bincount(flat, weights=(m * F)[ok], minlength=shape[0] * shape[1])
    return M, MF


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("test")
    ap.add_argument("ref")
    ap.add_argument("--time", type=float, default=None, help="us (default: the last snapshot)")
    ap.add_argument("--cell", type=float, default=None, help="mm (default: 4 x the reference's median h / 1.5)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    test, ref = snapshot(a.test, a.time), snapshot(a.ref, a.time)
    h = float(np.median(ref["smoothing_length"]))
    cell = a.cell or 4 * h / 1.5
    pellet = ref["material"] == 1
    x0 = ref["initial_position"][pellet][:, :2]
    lo = x0.min(axis=0) - 1e-9
    shape = np.ceil((x0.max(axis=0) - lo) / cell).astype(int) + 1
    Mr, MFr = deposit(ref, cell, lo, shape)
    Mt, MFt = deposit(test, cell, lo, shape)
    both = (Mr > 0) & (Mt > 0)
    Fr, Ft = MFr[both] / Mr[both], MFt[both] / Mt[both]
    err = np.abs(Ft - Fr)
    L1 = float(np.sum(Mr[both] * err) / np.sum(Mr[both]))
    depth = (np.nonzero(both)[0] // shape[1] + 0.5) * cell + lo[0]

    log = open(os.path.join(a.test, "log.txt")).read()
    regs = [(int(s), float(t), float(k)) for s, t, k in
            re.findall(r"regularised at step (\d+), t = ([-0-9.e+]+) us: .*?, ([-0-9.e+]+) of kinetic", log)]
    shell = None
    shell_errors = (None, None)
    shock_depths = []
    front = os.path.join(a.ref, "front.csv")
    if regs and os.path.exists(front):
        tr = np.loadtxt(front, delimiter=",", skiprows=1, ndmin=2)
        for _, t, _ in regs:  # the regularisations before the snapshot: the shells it can show
            if tr.size and tr[0, 0] <= t <= min(tr[-1, 0], test["time"]):
                shock_depths.append(float(np.interp(t, tr[:, 0], tr[:, 1])))
        near = np.zeros(len(depth), bool)
        for X in shock_depths:
            near |= np.abs(depth - X) <= 2 * h
        if near.any() and (~near).any() and err[~near].mean() > 0:
            shell = float(err[near].mean() / err[~near].mean())
            shell_errors = (float(err[near].mean()), float(err[~near].mean()))
    jumps = [(int(n), float(b), float(af), float(noise)) for n, b, af, noise in re.findall(
        r"burn rate across the regularisation at step (\d+): before ([-0-9.e+]+), after ([-0-9.e+]+) "
        r"\(1/us; the mean step-to-step change before it ([-0-9.e+]+)\)", log)]
    summary = json.load(open(os.path.join(a.test, "summary.json")))
    out = {"test": a.test, "reference": a.ref, "time_us": test["time"], "cell_mm": cell,
           "F_L1": L1, "shell_index": shell, "shell_mean_errors": {"near": shell_errors[0], "elsewhere": shell_errors[1]},
           "shock_depths_mm": shock_depths,
           "regularisations": len(regs), "kinetic_to_heat": [k for _, _, k in regs],
           "burn_rate_jumps": [{"step": n, "before": b, "after": af, "step_change": noise}
                               for n, b, af, noise in jumps],
           "drift": summary.get("drift"),
           "particles": {"test": int(len(test["mass"])), "reference": int(len(ref["mass"]))}}
    print(f"{a.test} against {a.ref} at t = {test['time']:.4g} us, cells {cell * 1e3:.3g} um:")
    print(f"  F error (mass-weighted L1)  {L1:.4f}")
    print(f"  shell index                 {'n/a (no regularisation inside the front trajectory)' if shell is None else f'{shell:.3f}'}"
          f"  ({len(shock_depths)} shock depths: {', '.join(f'{x:.3f}' for x in shock_depths)} mm)")
    if shell is not None:
        print(f"  mean |F - F_ref| near them {shell_errors[0]:.3g}, elsewhere {shell_errors[1]:.3g}")
    print(f"  regularisations             {len(regs)}, kinetic energy to heat each: "
          f"{', '.join(f'{k:.2e}' for _, _, k in regs) if regs else '-'}")
    if jumps:
        rel = [abs(af - b) / max(abs(b), 1e-300) for _, b, af, _ in jumps]
        scale = [noise / max(abs(b), 1e-300) for _, b, _, noise in jumps]
        print(f"  burn-rate jumps               {len(jumps)}: |after - before| / before median {np.median(rel):.3g}, "
              f"max {max(rel):.3g}; the step-to-step change between regularisations, median {np.median(scale):.3g}")
    print(f"  drift                       {summary.get('drift')}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
