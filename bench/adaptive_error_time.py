#!/usr/bin/python3
"""Issue 12, item 9 (1D): run time against error of mode ahead beside fixed-resolution runs.

  bench/adaptive_error_time.py

The inert 1D impact (d = 50 um at 2.2 km/s, examples/1d/flyer_inert.toml, to 0.4 us) scored by
`ignis compare` (the report's Eqs. 3.1-3.7: E_a, E_M, Delta_T, e_S) against the independent
Lagrangian solution (tools/lagrangian_1d.py, 800 cells per flyer, every 0.02 ns; made here
if missing, ~40 s):
- standard SPH at d/dx = 40, 80, 160, 320;
- mode ahead at the same finest d/dx (base d/dx / 8);
- standard SPH with about the time-mean particle count of each ahead run (equal particles).
One run at a time (wall times comparable). Writes bench/out/adaptive_error_time.csv, the
PNG bench/adaptive_error_time_1d.png (tools/plot_error_vs_time.py) and a Markdown table.
"""
import csv
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.environ.get("IGNIS", os.path.join(ROOT, "build", "ignis"))
OUT = os.path.join(ROOT, "bench", "out", "adaptive_error_time")
REF = os.path.join(ROOT, "bench", "out", "lagrangian_d50_v2.2_fine")
DECK = os.path.join(ROOT, "examples", "1d", "flyer_inert.toml")


def run(name, sets):
    out = os.path.join(OUT, name)
    subprocess.run([IGNIS, "run", "--overwrite", DECK, "--out", out, "--set", "output.snapshots=false",
                    *sum((["--set", s] for s in sets), [])], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return out, json.load(f)


def main():
    os.makedirs(OUT, exist_ok=True)
    if not os.path.exists(os.path.join(REF, "gauges.csv")):
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "lagrangian_1d.py"), "--thickness-um", "50",
                        "--velocity-km-s", "2.2", "--pellet-mm", "1.5", "--cells-per-flyer", "800",
                        "--interval-ns", "0.02", "--t-end", "0.4", "--out", REF], check=True,
                       stdout=subprocess.DEVNULL)
    rows = []
    for r in (40, 80, 160, 320):
        for name, sets in (("standard", ["resolution.mode=standard"]), ("ahead", ["resolution.mode=ahead"])):
            d, s = run(f"{name}_r{r}", [f"resolution.d_over_dx={r}", *sets])
            rows.append({"name": name, "d_over_dx": r, "dir": d, "wall_s": s["wall_s"],
                         "particles": s["particles"]["time_mean"], "particle_steps": s["particle_steps"]})
        # A fixed run with the ahead run's time-mean particle count: flyer + 1.5 mm pellet.
        mean = rows[-1]["particles"]
        r_eq = max(4, round(mean / (1 + 1.5 / 0.05)))
        d, s = run(f"equal_r{r}", [f"resolution.d_over_dx={r_eq}", "resolution.mode=standard"])
        rows.append({"name": "standard, equal particles", "d_over_dx": r_eq, "dir": d, "wall_s": s["wall_s"],
                     "particles": s["particles"]["time_mean"], "particle_steps": s["particle_steps"]})
    path = os.path.join(OUT, "compare.json")
    subprocess.run([IGNIS, "compare", *[r["dir"] for r in rows], REF, "--p-trig", "0.5", "--json", path],
                   check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        for row, e in zip(rows, json.load(f)["runs"]):
            row.update(E_a=e["E_a"], E_M=e["E_M"], Delta_T=e["Delta_T_us"], e_S=e["e_S"])
    table = os.path.join(ROOT, "bench", "out", "adaptive_error_time.csv")
    with open(table, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["name", "d_over_dx", "E_a", "E_M", "Delta_T", "e_S", "wall_s"],
                           extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_error_vs_time.py"), table, "--out",
                    os.path.join(ROOT, "bench", "adaptive_error_time_1d.png")], check=True)
    print("| run | d/dx (finest) | particles (time mean) | particle-steps | wall (s) | E_a | E_M | Delta_T (ns) | e_S |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r['d_over_dx']} | {r['particles']:.0f} | {r['particle_steps']:.3g} | "
              f"{r['wall_s']:.2f} | {r['E_a']:.4f} | {r['E_M']:.4f} | {r['Delta_T'] * 1e3:.3f} | {r['e_S']:.3f} |")


if __name__ == "__main__":
    main()
