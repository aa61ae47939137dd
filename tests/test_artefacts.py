#!/usr/bin/python3
"""tools/artefacts.py on two synthetic run directories whose answers are known by hand.

The reference: a pellet of 40 x 20 particles, 10 um apart (Lagrangian coordinates), F = 0.2
everywhere, the shock at depth 0.1 mm when the test regularised. The test: the same F but
0.6 in the two columns at depth 0.095-0.105 mm (within 2 h of the shock), 0.3 at one other
column. Expected, on cells of one particle each (--cell 0.01):
  F error = (2 columns x 0.4 + 1 column x 0.1) / 40 columns = 0.0225,
  shell index = mean error near the shock / mean error elsewhere, where "near" is a cell
  centre within 2 h = 0.025 mm of depth 0.1 (cells [0.005 + 0.01 i, 0.015 + 0.01 i), centres
  0.01 (i + 1)): 5 columns (0.08-0.12), 2 of them at 0.4 -> 0.8 / 5; elsewhere 35 columns,
  one at 0.1 -> 0.1 / 35; index = (0.8 / 5) / (0.1 / 35) = 56,
and the burn-rate jump of the log line: |2 - 1| / 1 = 1.
"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_dir(path, F, log):
    os.makedirs(os.path.join(path, "snapshots"))
    nx, ny, dx = 40, 20, 0.01
    x0 = np.array([[(i + 0.5) * dx, (j + 0.5) * dx, 0.0] for i in range(nx) for j in range(ny)])
    with h5py.File(os.path.join(path, "snapshots", "0000.h5"), "w") as h:
        h.attrs["time"] = np.array([0.1])
        h["initial_position"] = x0
        h["mass"] = np.full(len(x0), 1.6e-4)
        h["material"] = np.ones(len(x0), dtype=np.int64)
        h["burn_fraction"] = np.array([F(p[0]) for p in x0])
        h["smoothing_length"] = np.full(len(x0), 0.0125)
    with open(os.path.join(path, "log.txt"), "w") as f:
        f.write(log)
    with open(os.path.join(path, "summary.json"), "w") as f:
        json.dump({"drift": {"mass": 0, "momentum": 0, "energy": 1e-13}}, f)
    with open(os.path.join(path, "front.csv"), "w") as f:
        f.write("t_us,depth_mm\n0,0\n0.1,0.2\n")  # the shock at 0.1 mm at t = 0.05 us


def main():
    with tempfile.TemporaryDirectory() as tmp:
        ref, test = os.path.join(tmp, "ref"), os.path.join(tmp, "test")
        run_dir(ref, lambda x: 0.2, "")
        shell = lambda x: 0.6 if 0.09 < x < 0.11 else (0.3 if 0.3 < x < 0.31 else 0.2)
        run_dir(test, shell,
                "regularised at step 50, t = 0.05 us: 10 leaves, 1.0e-4 of kinetic energy to heat\n"
                "burn rate across the regularisation at step 50: before 1.000000e+00, after 2.000000e+00 "
                "(1/us; the mean step-to-step change before it 1.000e-02)\n")
        out = os.path.join(tmp, "a.json")
        subprocess.run([sys.executable, os.path.join(ROOT, "tools", "artefacts.py"), test, ref, "--cell", "0.01",
                        "--json", out], check=True, stdout=subprocess.DEVNULL)
        a = json.load(open(out))
        failures = []
        if abs(a["F_L1"] - 0.0225) > 1e-12:
            failures.append(f"F error {a['F_L1']} != 0.0225")
        if abs(a["shell_index"] - (0.8 / 5) / (0.1 / 35)) > 1e-9:
            failures.append(f"shell index {a['shell_index']} != {(0.8 / 5) / (0.1 / 35)}")
        if a["shock_depths_mm"] != [0.1]:
            failures.append(f"shock depths {a['shock_depths_mm']} != [0.1]")
        jumps = a["burn_rate_jumps"]
        if len(jumps) != 1 or jumps[0]["after"] != 2.0 or jumps[0]["before"] != 1.0:
            failures.append(f"burn-rate jumps {jumps}")
        if failures:
            sys.exit("test_artefacts: " + "; ".join(failures))
        print("test_artefacts: ok")


if __name__ == "__main__":
    main()
