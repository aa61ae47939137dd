#!/usr/bin/python3
"""Shock capturing against the independent Lagrangian solution (issue 10).

  bench/shock_capture.py front [RES...]      # d = 50 um at 2.2 km/s: peaks, arrivals, E_a, E_M, dT
  bench/shock_capture.py schemes [RES]       # the same for each dissipation scheme at one d/dx
  bench/shock_capture.py plateau [RES...]    # d = 200 um at 1.5 km/s: the plateau's flatness
  bench/shock_capture.py detonation          # a steady detonation's speed against D_CJ
  bench/shock_capture.py overshoot [H...]    # the steady front's overshoot against alpha and strength

Gauges every 0.05 ns (and their per-interval maxima); the reference is tools/lagrangian_1d.py
at 800 cells per flyer thickness sampled every 0.02 ns (written to bench/out/ once, 40 s).
Peaks are each gauge's largest pressure (gauges_max.csv), arrivals the 0.5 GPa crossing;
E_a, E_M, Delta_T are `ignis compare` (Eqs. 3.5-3.7, P_trig 0.5 GPa). The plateau study
reads the 0.1 and 0.3 mm gauges over 25 ns from where they first reach 98 % of the
impedance-match pressure (4.044 GPa, tools/lagrangian_1d.py's impedance_match(1.5)): the
largest pressure there, and the smallest after it (the undershoot that follows an overshoot;
a monotone rise has none).
The detonation study runs d = 50 um at 3.0 km/s into a 6.5 mm pellet (the reactive deck) at
spacings 10, 5, 2.5 and 1.25 um with h = 2 and 1.5 dx, with and without the viscosity of
receding pairs in the products (dissipation.expansion), and fits the front's trajectory
(front.csv) over 3-5.8 mm, well past the overdriven start; it also reads the pressure 0.1 and
0.3 mm behind the pressure peak at 1.0 us (falling in the Taylor wave behind a CJ wave,
flat on the uniform state behind a weak detonation). The overshoot study reads the particles themselves: a 200 um flyer at 1.0-4.0 km/s (2.4-17
GPa in the pellet), d/dx = 80, static alpha 1-1.75, at 0.06 us; the plateau is the median
pressure 25-55 particles behind the front's half-pressure point, the overshoot the largest
and the undershoot the smallest pressure after it within 25 particles. Runs go to
bench/out/shock/, one at a time; tables
print as Markdown. IGNIS_SET="key=value ..." adds settings to every run.
"""
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.environ.get("IGNIS", os.path.join(ROOT, "build", "ignis"))
OUT = os.path.join(ROOT, "bench", "out", "shock")
DECK = os.path.join(ROOT, "examples", "1d", "flyer_inert.toml")
REF = os.path.join(ROOT, "bench", "out", "lagrangian_d50_v2.2_fine")
# Settings added to every run (IGNIS_SET="key=value key=value"), e.g. a scheme to compare.
EXTRA = os.environ.get("IGNIS_SET", "").split()
GAUGES = ["0.02", "0.3", "0.5", "0.7", "0.9"]
SCHEMES = {
    "default (static 1.5, beta 4 alpha, h 1.5 dx)": [],
    "static 1, beta 4 alpha, h 2 dx (the default before stop 28)": [
        "dissipation.alpha=1", "resolution.h_over_dx=2"],
    "report VAD (A 5, beta 2 alpha, lambda, h 1.5 dx)": [
        "dissipation.mode=variable", "dissipation.amplitude=5", "dissipation.beta_ratio=2"],
    "report SAD 1 (alpha = lambda = 1, h 1.5 dx)": [
        "dissipation.alpha=1", "dissipation.conduction=1", "dissipation.beta_ratio=2"],
    "static 1, beta 4 alpha, h 1.5 dx": ["dissipation.alpha=1"],
    "static 1.5, beta 4 alpha, h 2 dx": ["resolution.h_over_dx=2"],
    "static 1, beta 2 alpha, h 2 dx": [
        "dissipation.alpha=1", "dissipation.beta_ratio=2", "resolution.h_over_dx=2"],
    "Cullen-Dehnen, alpha_max 1, beta 4 alpha, h 1.5 dx": ["dissipation.mode=cullen_dehnen"],
    "static 1.5 + van Leer reconstruction, h 1.5 dx": ["dissipation.reconstruction=van_leer"],
}


def reference():
    if not os.path.exists(os.path.join(REF, "gauges.csv")):
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "lagrangian_1d.py"),
                        "--thickness-um", "50", "--velocity-km-s", "2.2", "--cells-per-flyer",
                        "800", "--t-end", "0.4", "--interval-ns", "0.02", "--out", REF],
                       check=True, stdout=subprocess.DEVNULL)
    return REF


def run(name, sets):
    out = os.path.join(OUT, name)
    args = [IGNIS, "run", "--overwrite", DECK, "--out", out, "--set", "output.snapshots=false",
            "--set", "gauges.interval_ns=0.05", "--set", "threads=1"]
    for s in [*sets, *EXTRA]:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return out, json.load(f)


def columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    data = [[float(x) for x in r] for r in rows[1:]]
    return {h: [r[i] for r in data] for i, h in enumerate(head)}


def arrival(t, P, trig=0.5):
    for k in range(1, len(t)):
        if P[k - 1] < trig <= P[k]:
            return t[k - 1] + (trig - P[k - 1]) / (P[k] - P[k - 1]) * (t[k] - t[k - 1])
    return float("nan")


def scores(out):
    path = os.path.join(OUT, "compare.json")
    subprocess.run([IGNIS, "compare", out, REF, "--p-trig", "0.5", "--json", path], check=True,
                   stdout=subprocess.DEVNULL)
    with open(path) as f:
        r = json.load(f)["runs"][0]
    return r["E_a"], r["E_M"], r["Delta_T_us"] * 1e3


def front_row(label, out, summary):
    g, m, ref = (columns(os.path.join(out, "gauges.csv")),
                 columns(os.path.join(out, "gauges_max.csv")), columns(os.path.join(REF, "gauges.csv")))
    cells = []
    for depth in GAUGES:
        key = f"P_{depth}mm"
        dp = max(m[key]) / max(ref[key]) - 1
        dt = (arrival(g["t_us"], g[key]) - arrival(ref["t_us"], ref[key])) * 1e3
        cells.append(f"{100 * dp:+.1f} % / {dt:+.2f}")
    Ea, EM, dT = scores(out)
    print(f"| {label} | " + " | ".join(cells) + f" | {Ea:.4f} | {EM:.4f} | {dT:.2f} | "
          f"{summary['wall_s']:.2f} |", flush=True)


def header(first):
    print(f"| {first} | " + " | ".join(f"{d} mm: peak / arrival (ns)" for d in GAUGES) +
          " | E_a | E_M | Delta_T (ns) | wall (s) |")
    print("|---" * (len(GAUGES) + 5) + "|")


def front(resolutions):
    reference()
    header("d/dx")
    for r in resolutions:
        out, s = run(f"front_r{r}", [f"resolution.d_over_dx={r}"])
        front_row(str(r), out, s)


def schemes(r):
    reference()
    header(f"scheme (d/dx = {r})")
    for k, (label, sets) in enumerate(SCHEMES.items()):
        out, s = run(f"scheme{k}_r{r}", [f"resolution.d_over_dx={r}", *sets])
        front_row(label, out, s)


def plateau(resolutions):
    P0 = 4.0443
    print("| d/dx | 0.1 mm: max / min after it, over 25 ns | 0.3 mm: max / min after it | wall (s) |")
    print("|---|---|---|---|")
    for r in resolutions:
        out, s = run(f"plateau_r{r}", [f"resolution.d_over_dx={r}", "flyer.thickness_um=200",
                                       "flyer.velocity_km_s=1.5", "time.end_us=0.13",
                                       "gauges.positions_mm=[0.1, 0.3]"])
        g = columns(os.path.join(out, "gauges.csv"))
        cells = []
        for key in ("P_0.1mm", "P_0.3mm"):
            t, P = g["t_us"], g[key]
            k0 = next(k for k in range(len(P)) if P[k] > 0.98 * P0)
            seg = [P[k] for k in range(k0, len(P)) if t[k] < t[k0] + 0.025]
            top = seg.index(max(seg))
            cells.append(f"{100 * (max(seg) / P0 - 1):+.1f} % / {100 * (min(seg[top:]) / P0 - 1):+.1f} %")
        print(f"| {r} | {cells[0]} | {cells[1]} | {s['wall_s']:.2f} |", flush=True)


def behind_the_front(out):
    """The pressure 0.1 and 0.3 mm behind the pressure peak in the last snapshot: falling in
    the Taylor wave behind a CJ detonation, flat on the uniform state of a weak one."""
    import glob
    import h5py
    import numpy as np
    with h5py.File(sorted(glob.glob(os.path.join(out, "snapshots", "*.h5")))[-1]) as h:
        x, P = h["position"][:, 0], h["pressure"][:]
    o = np.argsort(x)
    x, P = x[o], P[o]
    peak = x[np.argmax(P)]
    return [P[int(np.searchsorted(x, peak - d))] for d in (0.1, 0.3)]


def detonation():
    deck = os.path.join(ROOT, "examples", "1d", "flyer_reactive.toml")
    print("| spacing (um) | h / dx | dissipation.expansion | D (mm/us) | D / D_CJ - 1 | "
          "P 0.1 / 0.3 mm behind the peak (GPa) | wall (s) |")
    print("|---|---|---|---|---|---|---|")
    for r, spacing in ((5, 10), (10, 5), (20, 2.5), (40, 1.25)):
        for eta in (2.0, 1.5):
            for expansion in ("none", "products"):
                out = os.path.join(OUT, f"det_r{r}_h{eta}_{expansion}")
                args = [IGNIS, "run", "--overwrite", deck, "--out", out,
                        "--set", "output.snapshot_interval_us=1.0",
                        "--set", "flyer.velocity_km_s=3.0", "--set", f"resolution.d_over_dx={r}",
                        "--set", "pellet.length_mm=6.5", "--set", "time.end_us=1.0",
                        "--set", "gauges.positions_mm=[0.5]", "--set", f"resolution.h_over_dx={eta}",
                        "--set", f"dissipation.expansion={expansion}", "--set", "threads=1"]
                for extra in EXTRA:
                    args += ["--set", extra]
                subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                f = columns(os.path.join(out, "front.csv"))
                pts = [(t, x) for t, x in zip(f["t_us"], f["depth_mm"]) if 3.0 <= x <= 5.8]
                mt = sum(p[0] for p in pts) / len(pts)
                mx = sum(p[1] for p in pts) / len(pts)
                D = sum((p[0] - mt) * (p[1] - mx) for p in pts) / sum((p[0] - mt) ** 2 for p in pts)
                with open(os.path.join(out, "summary.json")) as fh:
                    s = json.load(fh)
                D_CJ = s["reaction"]["D_CJ_mm_us"]
                P1, P3 = behind_the_front(out)
                print(f"| {spacing} | {eta} | {expansion} | {D:.4f} | {100 * (D / D_CJ - 1):+.2f} % | "
                      f"{P1:.2f} / {P3:.2f} | {s['wall_s']:.1f} |", flush=True)


def front_profile(out):
    """The steady front in the last snapshot, in the pellet's particles: the plateau (median
    pressure 25-55 particles behind the front's half-pressure point), the largest pressure
    within 25 particles behind that point and the smallest between the two, over the plateau."""
    import glob
    import h5py
    import numpy as np
    with h5py.File(sorted(glob.glob(os.path.join(out, "snapshots", "*.h5")))[-1]) as h:
        x, P, mat = h["position"][:, 0], h["pressure"][:], h["material"][:]
    pellet = mat == mat.max()
    x, P = x[pellet], P[pellet]
    o = np.argsort(x)
    P = P[o]
    i = int(np.where(P > 0.5 * P.max())[0].max())
    plateau = float(np.median(P[i - 55:i - 25]))
    seg = P[i - 25:i + 1]
    k = int(np.argmax(seg))
    under = float(seg[:k].min()) if k > 0 else plateau
    return plateau, seg.max() / plateau - 1, under / plateau - 1


def overshoot(h_over_dx):
    alphas = (1.0, 1.25, 1.5, 1.75)
    for eta in h_over_dx:
        print(f"\nh = {eta} dx; each cell: overshoot / undershoot of the plateau\n")
        print("| v_f (km/s) | plateau (GPa) | " + " | ".join(f"alpha {a}" for a in alphas) + " |")
        print("|---|---|" + "---|" * len(alphas))
        for v in (1.0, 1.5, 2.2, 3.0, 4.0):
            cells, P0 = [], None
            for a in alphas:
                out = os.path.join(OUT, f"overshoot_h{eta}_v{v}_a{a}")
                args = [IGNIS, "run", "--overwrite", DECK, "--out", out, "--set", "threads=1",
                        "--set", "resolution.d_over_dx=80", "--set", "flyer.thickness_um=200",
                        "--set", f"flyer.velocity_km_s={v}", "--set", "time.end_us=0.06",
                        "--set", "output.snapshot_interval_us=0.06",
                        "--set", f"dissipation.alpha={a}", "--set", f"resolution.h_over_dx={eta}"]
                for extra in EXTRA:
                    args += ["--set", extra]
                subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                plateau, over, under = front_profile(out)
                P0 = P0 or plateau
                cells.append(f"{100 * over:+.1f} / {100 * under:+.1f} %")
            print(f"| {v} | {P0:.2f} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "front"
    args = [int(a) for a in sys.argv[2:]] if what != "overshoot" else []
    os.makedirs(OUT, exist_ok=True)
    if what == "front":
        front(args or [20, 40, 80, 160])
    elif what == "schemes":
        schemes(args[0] if args else 80)
    elif what == "plateau":
        plateau(args or [20, 40, 80, 160])
    elif what == "detonation":
        detonation()
    elif what == "overshoot":
        overshoot([float(a) for a in sys.argv[2:]] or [1.5, 2.0])
    else:
        sys.exit(__doc__)
