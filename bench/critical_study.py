#!/usr/bin/python3
"""Critical flyer velocities of Table 5.1 at several resolutions, both criteria (issue 10).

  bench/critical_study.py [--res 20,40,80,160] [--thickness 12.5,25,50,100,200]
                          [--max-cost C] [--set key=value ...] [--tag NAME] [--hi-add A]

For every thickness d and resolution d/dx: `ignis sweep --critical` on
examples/1d/flyer_reactive.toml (pellet 3 mm, 0.8 us, the report's F0max presets), with
f_d > 0 (detonates within the pellet and time) and with f_d >= 1 (L_run <= L0 = 1 mm); each
search ends with `--check 4` runs beside its bracket that check the outcome is monotonic.
Runs stop at detonation (nothing after it changes the outcome). --max-cost skips the cases
whose cost (r/20)^2 (200/d)^2 exceeds C (1 = d = 200 um at d/dx = 20, about 0.03 s a run).

Output: bench/out/critical/<tag>/... (searches resume: a finished one is read back) and a
Markdown table on stdout; bench/out/critical/<tag>.json holds every figure.
"""
import argparse
import json
import os
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.environ.get("IGNIS", os.path.join(ROOT, "build", "ignis"))
DECK = os.path.join(ROOT, "examples", "1d", "flyer_reactive.toml")
JOBS = int(os.environ.get("JOBS", "2"))
TABLE_5_1 = {12.5: 3.0, 25: 2.7, 50: 2.2, 100: 1.7, 200: 1.5}


def search(out, d, r, criterion, sets, lo, hi):
    done = os.path.join(out, "critical.json")
    start = time.time()
    if not os.path.exists(done):
        args = [IGNIS, "sweep", DECK, "--critical", f"flyer.velocity_km_s={lo}:{hi}",
                "--tol", "0.01", "--criterion", criterion, "--jobs", str(JOBS), "--check", "4",
                "--out", out]
        for s in [f"flyer.thickness_um={d}", f"resolution.d_over_dx={r}",
                  "output.snapshots=false", "reaction.stop_at_detonation=true", *sets]:
            args += ["--set", s]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    with open(done) as f:
        c = json.load(f)
    c["wall_s"] = time.time() - start
    return c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--res", default="20,40,80,160")
    ap.add_argument("--thickness", default="12.5,25,50,100,200")
    ap.add_argument("--max-cost", type=float, default=1e9)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="default")
    ap.add_argument("--hi-add", type=float, default=0.0,
                    help="km/s added to the upper ends of the brackets (v + 0.8, v + 1.2)")
    a = ap.parse_args()
    res = [int(x) for x in a.res.split(",")]
    ds = [float(x) if "." in x else int(x) for x in a.thickness.split(",")]
    base = os.path.join(ROOT, "bench", "out", "critical", a.tag)
    rows = []
    print("| d (um) | d/dx | v_c, f_d > 0 (km/s) | v_c, f_d >= 1 (km/s) | Table 5.1 | runs | "
          "monotonic | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for d in ds:
        v = TABLE_5_1[d]
        for r in res:
            if (r / 20) ** 2 * (200 / d) ** 2 > a.max_cost:
                continue
            tag = f"d{d}_r{r}"
            det = search(os.path.join(base, tag + "_detonates"), d, r, "detonates", a.set,
                         round(0.6 * v, 2), round(v + 0.8 + a.hi_add, 2))
            wl0 = search(os.path.join(base, tag + "_within_L0"), d, r, "within_L0", a.set,
                         round(0.6 * v, 2), round(v + 1.2 + a.hi_add, 2))
            rows.append({"d_um": d, "d_over_dx": r, "detonates": det, "within_L0": wl0})
            mono = "yes" if det["monotonic"] and wl0["monotonic"] else "NO"
            print(f"| {d} | {r} | {det['critical']:.3f} | {wl0['critical']:.3f} | {v} | "
                  f"{det['runs']}+{wl0['runs']} | {mono} | {det['wall_s'] + wl0['wall_s']:.0f} |",
                  flush=True)
    with open(base + ".json", "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
