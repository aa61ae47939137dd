#!/usr/bin/python3
"""Particle count against time of runs (the regularisations' lines of each log.txt).

  plot_particle_counts.py RUN_DIR [RUN_DIR ...] [--label L ...] --out PNG

A run without regularisations keeps its scene's count (summary.json) from 0 to its end.
"""
import argparse
import json
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LINE = re.compile(r"regularised at step \d+, t = ([-0-9.e+]+) us: .*?(\d+) -> (\d+) particles")


def counts(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    t_end = summary["t_end_us"]
    t, n = [0.0], [summary["particles"]["initial"]]
    for line in open(os.path.join(run, "log.txt")):
        m = LINE.search(line)
        if m:
            ti, before, after = float(m.group(1)), int(m.group(2)), int(m.group(3))
            t += [ti, ti]
            n += [before, after]
    t.append(t_end)
    n.append(summary["particles"]["final"])
    return t, n, summary["particles"]["time_mean"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--label", action="append")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    labels = a.label or [os.path.basename(os.path.normpath(r)) for r in a.runs]
    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    for run, label in zip(a.runs, labels):
        t, n, mean = counts(run)
        ax.step(t, n, where="post", label=f"{label} (time mean {mean:,.0f})")
    ax.set_xlabel("t (µs)")
    ax.set_ylabel("particles")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize="small")
    fig.savefig(a.out, dpi=130)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
