#!/usr/bin/python3
"""The inert 1D studies of the report's section 3, run with ignis and scored with
`ignis compare` against the references of bench/reference_runs.sh.

  bench/inert_studies.py convergence [REF]   # d = 50 um, 2.2 km/s, d/dx = 10 ... 320 (the default)
  bench/inert_studies.py dissipation [REF]   # the report's SAD01..SAD10, VAD01..VAD10 (beta = 2
                                             # alpha, h = 1.5 dx) and the default; d/dx = 160
  bench/inert_studies.py stability           # 12.5 um at 3.3 km/s and 200 um at 1.5 km/s, d/dx = 40

REUSE=1 scores runs already in bench/out again instead of rerunning them (the wall times
are then those of the earlier runs).

REF is `lagrangian` (default: the independent finite-difference solution of
tools/lagrangian_1d.py, converged at 800 cells per flyer thickness, sampled every 0.02 ns:
bench/out/lagrangian_d50_v2.2_fine and _d25_v2.7_fine, see bench/RESULTS.md) or `sph` (the report's
choice: SPH with SAD 0.1 at d/dx = 1280 (d = 50) or 640 (d = 25), filtered after the shock
over 2 ns; bench/reference_runs.sh).

Runs go to bench/out/<study>/, one at a time (timings are single-core), and each study
prints a Markdown table; `convergence` also writes bench/out/convergence_<REF>.csv and the
PNG bench/convergence_d50_<REF>.png (tools/plot_error_vs_time.py).
"""
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.environ.get("IGNIS", os.path.join(ROOT, "build", "ignis"))
OUT = os.path.join(ROOT, "bench", "out")
DECK = os.path.join(ROOT, "examples", "1d", "flyer_inert.toml")
REFERENCES = {
    "lagrangian": ({50: ("lagrangian_d50_v2.2_fine", 2.2), 25: ("lagrangian_d25_v2.7_fine", 2.7)}, 0),
    "sph": ({50: ("ref_d50_r1280_sad01", 2.2), 25: ("ref_d25_r640_sad01", 2.7)}, 2),
}
REF_KIND = "lagrangian"
P_TRIG = 0.5  # GPa: below the weakest peak (0.9 mm gauge, d = 25 um) of these runs


def refs():
    return REFERENCES[REF_KIND][0]


def run(name, sets):
    out = os.path.join(OUT, name)
    summary = os.path.join(out, "summary.json")
    if os.environ.get("REUSE") and os.path.exists(summary):  # score old runs again, no rerun
        with open(summary) as f:
            return out, json.load(f)
    args = [IGNIS, "run", "--overwrite", DECK, "--out", out, "--set", "output.snapshots=false"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return out, json.load(f)


def compare(dirs, ref):
    path = os.path.join(OUT, "compare.json")
    subprocess.run([IGNIS, "compare", *dirs, os.path.join(OUT, ref), "--p-trig", str(P_TRIG),
                    "--ref-filter-ns", str(REFERENCES[REF_KIND][1]), "--json", path],
                   check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        return json.load(f)["runs"]


def convergence():
    rows = []
    dirs = []
    for r in (10, 20, 40, 80, 160, 320):
        d, s = run(f"convergence/d50_r{r}", ["flyer.thickness_um=50", "flyer.velocity_km_s=2.2",
                                             f"resolution.d_over_dx={r}"])
        dirs.append(d)
        rows.append({"name": "default d=50", "d_over_dx": r, "particles": s["particles"]["initial"],
                     "steps": s["steps"], "wall_s": s["wall_s"],
                     "rate": s["particle_steps_per_s"]})
    for row, e in zip(rows, compare(dirs, refs()[50][0])):
        row.update(E_a=e["E_a"], E_M=e["E_M"], Delta_T=e["Delta_T_us"], e_S=e["e_S"])
    with open(os.path.join(OUT, f"convergence_{REF_KIND}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["name", "d_over_dx", "E_a", "E_M", "Delta_T", "e_S",
                                          "wall_s"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_error_vs_time.py"),
                    os.path.join(OUT, f"convergence_{REF_KIND}.csv"), "--out",
                    os.path.join(ROOT, "bench", f"convergence_d50_{REF_KIND}.png")], check=True)
    print(f"reference: {REF_KIND}")
    print("| d/dx | particles | steps | wall (s) | particle-steps/s | E_a | E_M | Delta_T (ns) | e_S |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['d_over_dx']} | {r['particles']} | {r['steps']} | {r['wall_s']:.2f} | "
              f"{r['rate'] / 1e6:.2f} M | {r['E_a']:.4f} | {r['E_M']:.4f} | "
              f"{r['Delta_T'] * 1e3:.3f} | {r['e_S']:.3f} |")


# The report's settings: beta = 2 alpha, h = 1.5 dx, SAD with lambda = alpha.
REPORT = ["dissipation.beta_ratio=2", "resolution.h_over_dx=1.5"]


def sad(alpha):
    return ["dissipation.mode=static", f"dissipation.alpha={alpha}",
            f"dissipation.conduction={alpha}", *REPORT]


def vad(A):
    return ["dissipation.mode=variable", f"dissipation.amplitude={A}", *REPORT]


SETTINGS = [("SAD01", sad(0.1)), ("SAD02", sad(0.2)), ("SAD05", sad(0.5)), ("SAD10", sad(1.0)),
            ("VAD01", vad(1)), ("VAD03", vad(3)), ("VAD05", vad(5)), ("VAD10", vad(10)),
            ("default", [])]


def dissipation(resolution=160):
    print(f"d/dx = {resolution}; e_S normalised over the 9 settings of each thickness; "
          f"reference: {REF_KIND}")
    print("| setting | d (um) | E_a | E_M | Delta_T (ns) | e_S | wall (s) |")
    print("|---|---|---|---|---|---|---|")
    for d in (25, 50):
        ref, v = refs()[d]
        dirs, walls = [], []
        for name, sets in SETTINGS:
            out, s = run(f"dissipation/d{d}_{name}", [f"flyer.thickness_um={d}",
                                                      f"flyer.velocity_km_s={v}",
                                                      f"resolution.d_over_dx={resolution}", *sets])
            dirs.append(out)
            walls.append(s["wall_s"])
        for (name, _), e, w in zip(SETTINGS, compare(dirs, ref), walls):
            print(f"| {name} | {d} | {e['E_a']:.4f} | {e['E_M']:.4f} | "
                  f"{e['Delta_T_us'] * 1e3:.3f} | {e['e_S']:.3f} | {w:.1f} |")


def stability():
    print("| case | d/dx | exit | steps | wall (s) | energy drift |")
    print("|---|---|---|---|---|---|")
    for d, v in ((12.5, 3.3), (200, 1.5)):
        _, s = run(f"stability/d{d}_v{v}", [f"flyer.thickness_um={d}", f"flyer.velocity_km_s={v}",
                                            "resolution.d_over_dx=40", "pellet.length_mm=2"])
        print(f"| {d} um at {v} km/s | 40 | {s['exit']} | {s['steps']} | {s['wall_s']:.2f} | "
              f"{s['drift']['energy']:.1e} |")


if __name__ == "__main__":
    studies = {"convergence": convergence, "dissipation": dissipation, "stability": stability}
    if len(sys.argv) not in (2, 3) or sys.argv[1] not in studies:
        sys.exit(__doc__)
    if len(sys.argv) == 3:
        if sys.argv[2] not in REFERENCES:
            sys.exit(f"REF: expected one of {', '.join(REFERENCES)}, got {sys.argv[2]}")
        REF_KIND = sys.argv[2]
    os.makedirs(OUT, exist_ok=True)
    studies[sys.argv[1]]()
