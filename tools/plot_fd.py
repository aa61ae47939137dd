#!/usr/bin/python3
"""The ignition indicator f_d against flyer velocity, one curve per sweep (Fig. 5.2 style).

    plot_fd.py SWEEP_CSV [SWEEP_CSV...] --labels "d/dx = 10,d/dx = 20" --out fd.png

Each CSV is an `ignis sweep --vary flyer.velocity_km_s=...` sweep.csv. f_d < 0: no detonation
(max F - 1); f_d > 0: L0 / L_run. The dashed line is f_d = 0.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    key = next((k for k in rows[0] if k.endswith("velocity_km_s")), None) if rows else None
    if key is None:
        sys.exit(f"{path}: not a sweep over flyer.velocity_km_s")
    pts = sorted((float(r[key]), float(r["f_d"])) for r in rows if r["f_d"])
    return [p[0] for p in pts], [p[1] for p in pts]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csvs", nargs="+")
    ap.add_argument("--labels", default="")
    ap.add_argument("--title", default="")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else a.csvs
    if len(labels) != len(a.csvs):
        sys.exit("--labels: one label per CSV")
    fig, ax = plt.subplots(figsize=(6, 4))
    for path, label in zip(a.csvs, labels):
        v, fd = read(path)
        ax.plot(v, fd, "o-", label=label)
    ax.axhline(0, color="k", ls="--", lw=0.8)
    ax.set_xlabel("flyer velocity $v_f$ (km/s)")
    ax.set_ylabel("ignition indicator $f_d$")
    if a.title:
        ax.set_title(a.title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(a.out)


if __name__ == "__main__":
    main()
