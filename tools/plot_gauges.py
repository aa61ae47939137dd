#!/usr/bin/python3
"""Plot gauge pressure histories P(t) of one or more runs.

    plot_gauges.py RUN_DIR [RUN_DIR...] --gauges 0.02,0.7 --out fig.png

Reads RUN_DIR/gauges.csv (header t_us,P_<pos>mm,...); one panel per gauge, one curve per
run, labelled with the run directory's name.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display on compute nodes
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_gauges(path):
    """Returns (t, {name: P}) with names as in the header, e.g. "0.02"."""
    if not os.path.isfile(path):
        sys.exit(f"{path}: no such file")
    with open(path) as f:
        header = f.readline().strip().split(",")
    if not header or header[0] != "t_us":
        sys.exit(f"{path}:1: header must start with t_us")
    names = []
    for h in header[1:]:
        if not (h.startswith("P_") and h.endswith("mm")):
            sys.exit(f"{path}:1: column '{h}' is not of the form P_<pos>mm")
        names.append(h[2:-2])
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], {n: data[:, i + 1] for i, n in enumerate(names)}


def find_gauge(columns, wanted):
    """Matches by value so that "0.7" finds a column written as "0.70"."""
    for name, P in columns.items():
        try:
            if float(name) == float(wanted):
                return P
        except ValueError:
            if name == wanted:
                return P
    return None


def run_label(run_dir):
    return os.path.basename(os.path.normpath(run_dir))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--gauges", help="comma-separated positions in mm (default: all of the first run)")
    ap.add_argument("--out", default="gauges.png")
    ap.add_argument("--tmax", type=float, help="upper time limit (us)")
    args = ap.parse_args()

    tables = [(run_label(d), *read_gauges(os.path.join(d, "gauges.csv"))) for d in args.runs]
    gauges = args.gauges.split(",") if args.gauges else list(tables[0][2])

    fig, axes = plt.subplots(len(gauges), 1, figsize=(7, 2.6 * len(gauges)), sharex=True,
                             squeeze=False)
    for ax, g in zip(axes[:, 0], gauges):
        for label, t, cols in tables:
            P = find_gauge(cols, g)
            if P is None:
                print(f"warning: {label} has no gauge at {g} mm", file=sys.stderr)
                continue
            ax.plot(t, P, lw=1, label=label)
        ax.set_ylabel("P (GPa)")
        ax.set_title(f"gauge at {g} mm", fontsize="medium")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    axes[-1, 0].set_xlabel("t (µs)")
    if args.tmax is not None:
        axes[-1, 0].set_xlim(right=args.tmax)
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(args.out)


if __name__ == "__main__":
    main()
