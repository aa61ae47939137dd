#!/usr/bin/python3
"""Particle-to-particle noise of the burn fraction and pressure profiles of a 1D run.

    profile_noise.py RUN_DIR     -> prints "<F noise> <P noise in GPa>"

Noise is the RMS of each pellet particle's departure from the mean of its two neighbours,
F_i - (F_{i-1} + F_{i+1})/2, over the particles where 0 < F < 1 (the burning region), averaged
over the snapshots. A smooth profile gives ~0 (second differences of a resolved profile are
O(dx^2)); the high-frequency noise of Fig. 4.1a gives O(the noise amplitude).
"""
import glob
import sys

import h5py
import numpy as np


def noise(values, mask):
    d = values[1:-1] - 0.5 * (values[:-2] + values[2:])
    m = mask[1:-1]
    return float(np.sqrt(np.mean(d[m] ** 2))) if m.any() else 0.0


def main(run_dir):
    F_noise, P_noise = [], []
    for path in sorted(glob.glob(f"{run_dir}/snapshots/*.h5")):
        with h5py.File(path) as h:
            pellet = h["material"][:] == 1
            x = h["position"][:, 0][pellet]
            order = np.argsort(x)
            F = h["burn_fraction"][:][pellet][order]
            P = h["pressure"][:][pellet][order]
        burning = (F > 0) & (F < 1)
        if burning.sum() < 3:
            continue
        F_noise.append(noise(F, burning))
        P_noise.append(noise(P, burning))
    print(f"{np.mean(F_noise) if F_noise else 0:.3e} {np.mean(P_noise) if P_noise else 0:.3e}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
