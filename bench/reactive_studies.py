#!/usr/bin/python3
"""The reactive 1D studies of the report's sections 4 and 5, run with ignis.

  bench/reactive_studies.py critical [RES...]   # critical velocity, d = 12.5 ... 200 um
  bench/reactive_studies.py fd                  # f_d against v_f, d = 50 um, d/dx = 10 ... 160
  bench/reactive_studies.py f0max               # d = 25 um, F0max = 0.12, 0.13, 0.14
  bench/reactive_studies.py f0max_thin          # d = 12.5 um, F0max = 0.19, 0.20, 0.21
  bench/reactive_studies.py substeps            # Fig. 4.1: d = 100 um, 1.7 km/s, d/dx = 80
  bench/reactive_studies.py cost                # reactive over inert wall time
  bench/reactive_studies.py stability           # 12.5 um at 3.3 km/s, 200 um at 1.8 km/s

Every run uses examples/1d/flyer_reactive.toml (pellet 3 mm, 0.8 us, the report's
pre-determined simulated time) with the overrides shown. Output goes to bench/out/reactive/;
each study prints a Markdown table for bench/RESULTS.md.
"""
import csv
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.environ.get("IGNIS", os.path.join(ROOT, "build", "ignis"))
OUT = os.path.join(ROOT, "bench", "out", "reactive")
DECK = os.path.join(ROOT, "examples", "1d", "flyer_reactive.toml")
JOBS = int(os.environ.get("JOBS", "2"))
TABLE_5_1 = {12.5: 3.0, 25: 2.7, 50: 2.2, 100: 1.7, 200: 1.5}


def sets_args(sets):
    args = []
    for s in sets:
        args += ["--set", s]
    return args


def critical_velocity(name, d, sets, criterion, lo, hi):
    out = os.path.join(OUT, "critical", name)
    start = time.time()
    done = os.path.join(out, "critical.json")
    if os.path.exists(done):  # resume a study: this search has finished before
        with open(done) as f:
            c = json.load(f)
        return c["critical"], c["runs"], float("nan")
    subprocess.run([IGNIS, "sweep", DECK, "--critical", f"flyer.velocity_km_s={lo}:{hi}",
                    "--tol", "0.01", "--criterion", criterion, "--jobs", str(JOBS), "--out", out,
                    *sets_args([f"flyer.thickness_um={d}", "output.snapshots=false", *sets])],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "critical.json")) as f:
        c = json.load(f)
    return c["critical"], c["runs"], time.time() - start


def critical(resolutions):
    print("| d (um) | d/dx | energy form | v_c, f_d > 0 (km/s) | v_c, f_d >= 1 (km/s) | "
          "Table 5.1 | runs | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in resolutions:
        for form in ("standard", "literal"):
            for d, v in TABLE_5_1.items():
                sets = [f"resolution.d_over_dx={r}", f"eos.energy_form={form}"]
                tag = f"d{d}_r{r}_{form}"
                a, na, ta = critical_velocity(tag + "_detonates", d, sets, "detonates",
                                              0.5, round(v + 0.8, 2))
                b, nb, tb = critical_velocity(tag + "_within_L0", d, sets, "within_L0",
                                              0.5, round(v + 1.2, 2))
                print(f"| {d} | {r} | {form} | {a:.3f} | {b:.3f} | {v} | {na}+{nb} | "
                      f"{ta + tb:.0f} |", flush=True)


def vary(name, sets, lo, hi, step):
    out = os.path.join(OUT, name)
    subprocess.run([IGNIS, "sweep", DECK, "--vary", f"flyer.velocity_km_s={lo}:{hi}:{step}",
                    "--jobs", str(JOBS), "--out", out, *sets_args(["output.snapshots=false", *sets])],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "sweep.csv")) as f:
        return list(csv.DictReader(f)), out


def fd_table(rows_by_label):
    labels = list(rows_by_label)
    velocities = [r["flyer.velocity_km_s"] for r in rows_by_label[labels[0]]]
    print("| v_f (km/s) | " + " | ".join(labels) + " |")
    print("|---|" + "---|" * len(labels))
    for k, v in enumerate(velocities):
        print(f"| {v} | " + " | ".join(f"{float(rows_by_label[l][k]['f_d']):.3f}"
                                      for l in labels) + " |")
    print("| max f_d | " + " | ".join(f"{max(float(r['f_d']) for r in rows_by_label[l]):.3f}"
                                     for l in labels) + " |")


def fd():
    rows, dirs = {}, []
    for r in (10, 20, 40, 80, 160):
        rows[f"d/dx = {r}"], out = vary(f"fd_d50/r{r}", ["flyer.thickness_um=50",
                                                         f"resolution.d_over_dx={r}"],
                                        1.8, 2.5, 0.1)
        dirs.append(out + "/sweep.csv")
    fd_table(rows)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_fd.py"), *dirs,
                    "--labels", ",".join(rows), "--out", os.path.join(ROOT, "bench", "fd_d50.png")],
                   check=True)


def f0max():
    rows = {}
    for r in (20, 40):
        for F0 in (0.12, 0.13, 0.14):
            rows[f"F0max {F0}, d/dx {r}"], _ = vary(
                f"f0max_d25/F{F0}_r{r}", ["flyer.thickness_um=25", f"resolution.d_over_dx={r}",
                                          f"reaction.F0max={F0}"], 2.3, 3.2, 0.1)
    fd_table(rows)


def f0max_thin():
    """Section 5.2.2: d = 12.5 um, F0max = 0.19, 0.20, 0.21, d/dx = 40."""
    rows = {}
    for F0 in (0.19, 0.20, 0.21):
        rows[f"F0max {F0}, d/dx 40"], _ = vary(
            f"f0max_d12.5/F{F0}_r40", ["flyer.thickness_um=12.5", "resolution.d_over_dx=40",
                                       f"reaction.F0max={F0}"], 2.5, 3.3, 0.2)
    fd_table(rows)


def run(name, sets):
    out = os.path.join(OUT, name)
    subprocess.run([IGNIS, "run", "--overwrite", DECK, "--out", out, *sets_args(sets)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def substeps():
    """Fig. 4.1: the burn without sub-steps (N_sub,max = 1) and with them (1000), with the
    report's plain step over F0max and with ignis' landing on it."""
    base = ["flyer.thickness_um=100", "flyer.velocity_km_s=1.7", "resolution.d_over_dx=80",
            "time.end_us=0.5", "output.snapshot_interval_us=0.05"]
    print("| F0max crossing | N_sub,max | wall (s) | steps | sub-steps max | mean | mean step max | "
          "F noise | P noise (GPa) | max F | L_run (mm) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for crossing in ("step_over", "land"):
        for n in (1, 1000):
            name = f"substeps/{crossing}_n{n}"
            s = run(name, base + [f"reaction.substeps_max={n}", f"reaction.F0max_crossing={crossing}"])
            noise = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "profile_noise.py"),
                                    os.path.join(OUT, name)],
                                   check=True, capture_output=True, text=True).stdout.split()
            st = s["reaction"]["substeps"]
            L = s["L_run_mm"]
            print(f"| {crossing} | {n} | {s['wall_s']:.2f} | {s['steps']} | {st['max']} | "
                  f"{st['mean']:.2f} | {st['mean_of_step_max']:.2f} | {noise[0]} | {noise[1]} | "
                  f"{s['max_F']:.3f} | {'-' if L is None else round(L, 4)} |")


def cost():
    print("| case | d/dx | inert wall (s) | reactive wall (s) | ratio | inert steps | reactive steps | ratio per step |")
    print("|---|---|---|---|---|---|---|---|")
    for d, v in ((50, 1.9), (50, 2.3), (100, 1.5)):
        walls = {}
        for rx in ("false", "true"):
            best = None
            for rep in range(3):  # the median of three, the machine is shared
                s = run(f"cost/d{d}_v{v}_{rx}_{rep}", [f"flyer.thickness_um={d}",
                                                       f"flyer.velocity_km_s={v}",
                                                       "resolution.d_over_dx=40",
                                                       f"reaction.enabled={rx}",
                                                       "output.snapshots=false"])
                best = (best or []) + [(s["wall_s"], s["steps"])]
            best.sort()
            walls[rx] = best[1]
        (wi, si), (wr, sr) = walls["false"], walls["true"]
        print(f"| {d} um at {v} km/s | 40 | {wi:.2f} | {wr:.2f} | {wr / wi:.2f} | {si} | {sr} | "
              f"{(wr / sr) / (wi / si):.2f} |")


def stability():
    print("| case | d/dx | F0max | exit | max F | detonated | L_run (mm) | steps | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for d, v in ((12.5, 3.3), (200, 1.8)):
        s = run(f"stability/d{d}_v{v}", [f"flyer.thickness_um={d}", f"flyer.velocity_km_s={v}",
                                         "resolution.d_over_dx=40", "output.snapshots=false"])
        L = s["L_run_mm"]
        print(f"| {d} um at {v} km/s | 40 | {s['reaction']['F0max']} | {s['exit']} | "
              f"{s['max_F']:.3f} | {s['detonated']} | {L if L is None else round(L, 4)} | "
              f"{s['steps']} | {s['wall_s']:.1f} |")


if __name__ == "__main__":
    studies = {"critical": critical, "fd": fd, "f0max": f0max, "f0max_thin": f0max_thin,
               "substeps": substeps,
               "cost": cost, "stability": stability}
    if len(sys.argv) < 2 or sys.argv[1] not in studies:
        sys.exit(__doc__)
    os.makedirs(OUT, exist_ok=True)
    if sys.argv[1] == "critical":
        critical([int(r) for r in sys.argv[2:]] or [20, 40])
    else:
        studies[sys.argv[1]]()
