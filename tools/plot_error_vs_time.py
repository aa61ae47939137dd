#!/usr/bin/python3
"""Plot gauge error indicators against wall time, log-log, annotated with d/Delta.

    plot_error_vs_time.py errors.csv --out fig.png

The CSV has columns name,d_over_dx,E_a,E_M,Delta_T,e_S,wall_s. Rows sharing a name form one
series (a setting run at several resolutions), joined in order of d/Delta.
"""
import argparse
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")  # no display on compute nodes
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ["name", "d_over_dx", "E_a", "E_M", "Delta_T", "e_S", "wall_s"]
PANELS = [("E_a", "$E_a$"), ("E_M", "$E_M$"), ("Delta_T", r"$\Delta T$ (µs)"), ("e_S", "$e_S$")]


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"{path}: missing columns {', '.join(missing)}")
        rows = []
        for line, r in enumerate(reader, start=2):
            try:
                rows.append({"name": r["name"], **{c: float(r[c]) for c in COLUMNS[1:]}})
            except (TypeError, ValueError):
                sys.exit(f"{path}:{line}: bad number")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("csv")
    ap.add_argument("--out", default="error_vs_time.png")
    args = ap.parse_args()

    series = defaultdict(list)
    for r in read_rows(args.csv):
        series[r["name"]].append(r)

    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for ax, (key, label) in zip(axes.flat, PANELS):
        for name, rows in series.items():
            # Log axes cannot show zero errors (e.g. the reference itself): leave them out.
            pts = sorted((r for r in rows if r[key] > 0 and r["wall_s"] > 0),
                         key=lambda r: r["d_over_dx"])
            if not pts:
                continue
            ax.plot([r["wall_s"] for r in pts], [r[key] for r in pts], "o-", ms=4, label=name)
            for r in pts:
                ax.annotate(f"{r['d_over_dx']:g}", (r["wall_s"], r[key]),
                            textcoords="offset points", xytext=(4, 4), fontsize="x-small")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
    axes.flat[0].legend(fontsize="small", title="labels: d/Δ", title_fontsize="small")
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(args.out)


if __name__ == "__main__":
    main()
