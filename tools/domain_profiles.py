#!/usr/bin/python3
"""Section 6.2's figures for runs with open boundaries, against a reference run.

    domain_profiles.py REF RUN [RUN ...] [--lines 0.1,0.3,0.5] [--pressure-at 0.2]
                       [--burn-at 0.4] [--out PREFIX]

For each run directory: the particle count against time (Fig. 6.4; from domain.csv, the
reference's constant count from its summary.json), the pressure at --pressure-at and the
burn fraction at --burn-at along horizontal lines y = --lines mm (Fig. 6.7), and on each
line the burn fraction's error against the reference: the mean |F - F_ref| over the mean
F_ref, and the largest |F - F_ref|, on the x bins both runs cover (held particles, the open boundaries' buffers, are not
part of a run's solution). Values on a line are the mean over the particles within one
spacing of it, in bins of --bin um along x.

Writes PREFIX_particles.png and PREFIX_profiles.png and prints a Markdown table with each
run's wall time (and its share of the reference's), time-mean particle count and the
errors per line.
"""
import argparse
import csv
import glob
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def nearest_snapshot(run, t):
    files = sorted(glob.glob(os.path.join(run, "snapshots", "[0-9]*.h5")))
    if not files:
        sys.exit(f"{run}: no snapshots")
    times = []
    for f in files:
        with h5py.File(f, "r") as h:
            times.append(float(np.ravel(h.attrs["time"])[0]))
    k = int(np.argmin(np.abs(np.array(times) - t)))
    if abs(times[k] - t) > 0.01:
        sys.exit(f"{run}: no snapshot near t = {t} us (nearest {times[k]})")
    return files[k]


def line_profile(snapshot, field, y0, width, edges):
    """The mean of `field` over free particles within `width` of y = y0, per x bin (NaN where
    a bin holds none)."""
    with h5py.File(snapshot, "r") as h:
        x = h["position"][:]
        values = h[field][:]
        free = h["held"][:] == 0 if "held" in h else np.ones(len(values), bool)
    near = free & (np.abs(x[:, 1] - y0) < width)
    sums, _ = np.histogram(x[near, 0], edges, weights=values[near])
    counts, _ = np.histogram(x[near, 0], edges)
    with np.errstate(invalid="ignore"):
        return np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)


def particle_counts(run):
    """(t, particles) of a run: its domain.csv, or its constant count."""
    path = os.path.join(run, "domain.csv")
    if os.path.exists(path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
        return np.array([float(r["t_us"]) for r in rows]), np.array([float(r["particles"]) for r in rows])
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    return np.array([0.0, s["t_end_us"]]), np.array([s["particles"]["final"]] * 2, float)


def summary(run):
    with open(os.path.join(run, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("ref")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--lines", default="0.1,0.3,0.5", help="y of the lines (mm)")
    ap.add_argument("--pressure-at", type=float, default=0.2)
    ap.add_argument("--burn-at", type=float, default=0.4)
    ap.add_argument("--bin", type=float, default=0.0, help="bin width along x (um; 0: two spacings)")
    ap.add_argument("--out", default="fig_6_2")
    a = ap.parse_args()
    lines = [float(v) for v in a.lines.split(",")]
    runs = [a.ref] + a.runs
    names = [os.path.basename(os.path.normpath(r)) for r in runs]
    ref_sum = summary(a.ref)
    spacing = ref_sum["deck"]["flyer"]["thickness_um"] / ref_sum["deck"]["resolution"]["d_over_dx"] * 1e-3
    length = ref_sum["deck"]["pellet"]["length_mm"]
    edges = np.arange(0.0, length + 1e-9, a.bin * 1e-3 if a.bin > 0 else 2 * spacing)
    centres = 0.5 * (edges[1:] + edges[:-1])

    fig, ax = plt.subplots(figsize=(7, 4))
    for run, name in zip(runs, names):
        t, n = particle_counts(run)
        line, = ax.plot(t, n, label=name)
        mean = summary(run)["particles"]["time_mean"]
        ax.axhline(mean, ls="--", lw=0.8, color=line.get_color())
    ax.set_xlabel("t (us)")
    ax.set_ylabel("particles")
    ax.legend(fontsize=8)
    ax.set_title("particle count (dashed: time mean)")
    fig.tight_layout()
    fig.savefig(a.out + "_particles.png", dpi=120)

    colours = ["k", "g", "tab:orange", "b", "m"]
    styles = ["-", ":", "--", "-.", (0, (1, 3))]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    errors = {name: [] for name in names[1:]}
    for i, y0 in enumerate(lines):
        P = [line_profile(nearest_snapshot(r, a.pressure_at), "pressure", y0, spacing, edges) for r in runs]
        F = [line_profile(nearest_snapshot(r, a.burn_at), "burn_fraction", y0, spacing, edges) for r in runs]
        for j, name in enumerate(names):
            kw = dict(color=colours[i % len(colours)], ls=styles[j % len(styles)], lw=1)
            top.plot(centres, P[j], label=f"{name}, y = {y0} mm", **kw)
            bottom.plot(centres, F[j], **kw)
        for j, name in enumerate(names[1:], start=1):
            both = ~np.isnan(F[0]) & ~np.isnan(F[j])
            ref_mean = np.mean(F[0][both]) if both.any() else np.nan
            mean = np.mean(np.abs(F[j][both] - F[0][both])) / ref_mean if ref_mean > 0 else np.nan
            worst = np.max(np.abs(F[j][both] - F[0][both])) if both.any() else np.nan
            span = (centres[both].min(), centres[both].max()) if both.any() else (np.nan, np.nan)
            errors[name].append((mean, worst, span))
    top.set_ylabel(f"P at {a.pressure_at} us (GPa)")
    bottom.set_ylabel(f"F at {a.burn_at} us")
    bottom.set_xlabel("x (mm)")
    top.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(a.out + "_profiles.png", dpi=120)

    ref_wall = ref_sum["wall_s"]
    head = " | ".join(f"F error at {a.burn_at} us (mean; max; x compared), y = {y} mm" for y in lines)
    print(f"| run | wall (s) | share of the reference's | particles, time mean | {head} |")
    print("|---|---|---|---|" + "---|" * len(lines))
    print(f"| {names[0]} | {ref_wall:.1f} | 1 | {ref_sum['particles']['time_mean']:.0f} |" + " – |" * len(lines))
    for run, name in zip(runs[1:], names[1:]):
        s = summary(run)
        errs = " | ".join(f"{100 * e:.2f} %; {w:.3f} ({lo:.2f}-{hi:.2f} mm)" for e, w, (lo, hi) in errors[name])
        print(f"| {name} | {s['wall_s']:.1f} | {s['wall_s'] / ref_wall:.2f} | {s['particles']['time_mean']:.0f} | {errs} |")


if __name__ == "__main__":
    main()
