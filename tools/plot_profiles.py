#!/usr/bin/python3
"""Plot a particle field against x for a few snapshots of a run.

    plot_profiles.py RUN_DIR [--every K | --times 0.1,0.2] [--field pressure] --out fig.png

Reads RUN_DIR/snapshots/NNNN.h5: root datasets "position" (N x 3), "pressure", "density",
"velocity" (N x 3), "energy", "material", and the root attribute "time" (us).
"""
import argparse
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")  # no display on compute nodes
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

UNITS = {"pressure": "GPa", "density": "g/cm³", "energy": "", "velocity": "km/s"}


def snapshot_times(files):
    times = []
    for f in files:
        with h5py.File(f, "r") as h:
            times.append(float(h.attrs["time"]))
    return np.array(times)


def choose(files, times, every, wanted):
    """Indices of the snapshots to plot."""
    if wanted:
        # The snapshot nearest each requested time; duplicates collapse.
        return sorted({int(np.argmin(np.abs(times - t))) for t in wanted})
    if every:
        return list(range(0, len(files), every))
    return sorted(set(np.linspace(0, len(files) - 1, min(5, len(files))).astype(int)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("run", metavar="RUN_DIR")
    sel = ap.add_mutually_exclusive_group()
    sel.add_argument("--every", type=int, help="plot every K-th snapshot")
    sel.add_argument("--times", help="comma-separated times (us); the nearest snapshots")
    ap.add_argument("--field", default="pressure",
                    help="pressure, density, energy, velocity, ... (a root dataset)")
    ap.add_argument("--component", type=int, default=0,
                    help="component of an N x 3 field such as velocity (0 = x)")
    ap.add_argument("--out", default="profiles.png")
    args = ap.parse_args()

    files = sorted(glob.glob(os.path.join(args.run, "snapshots", "[0-9]*.h5")))
    if not files:
        sys.exit(f"no snapshots in {os.path.join(args.run, 'snapshots')}")
    if args.every is not None and args.every < 1:
        sys.exit("--every must be at least 1")
    times = snapshot_times(files)
    wanted = [float(t) for t in args.times.split(",")] if args.times else None

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i in choose(files, times, args.every, wanted):
        with h5py.File(files[i], "r") as h:
            if args.field not in h:
                sys.exit(f"{files[i]}: no dataset '{args.field}'")
            x = h["position"][:, 0]
            v = h[args.field][...]
        if v.ndim == 2:
            v = v[:, args.component]
        # Particles of a 3D slab share x, so points rather than a line.
        ax.scatter(x, v, s=1, rasterized=True, label=f"t = {times[i]:.4g} µs")
    name = args.field if args.component == 0 or args.field not in ("velocity", "position") \
        else f"{args.field}[{args.component}]"
    unit = UNITS.get(args.field, "")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel(f"{name} ({unit})" if unit else name)
    ax.set_title(os.path.basename(os.path.normpath(args.run)), fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", markerscale=6)
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(args.out)


if __name__ == "__main__":
    main()
