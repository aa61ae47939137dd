#!/usr/bin/env python3
"""Issue 14, item 6: strong scaling on 1 and 2 ranks against the OpenMP build, in one run.

The same 2D (or 3D) flyer deck runs REPEAT times each as
  serial, 1 thread | serial, 2 OpenMP threads | mpirun -np 2, 1 thread per rank
on this machine (2 cores); the table gives the median wall time of each, the speed-ups over
the serial run, and for the distributed run the communication per step against the halo:
the bytes the ranks sent per step (summary.json parallel.bytes_sent_per_step) beside what
the halo's size predicts (fills per step x halo particles x bytes per particle, plus the
per-step refreshes of single arrays). Run it on an idle machine.

  /usr/bin/python3 bench/mpi_scaling.py [--dim 2] [--res 15] [--repeat 3] [--mode standard]

--mode picks resolution.mode (standard, ahead, zoned, uniform); the table then also gives
each variant's particle-steps and the largest gauge difference from the serial run.
--deck runs another deck (relative to the source tree), --set adds settings after the
script's own, e.g. section 6.2's moving domain:
  bench/mpi_scaling.py --deck examples/2d/flyer_variable_domain_ref.toml --t-end 0.3 \
      --set domain.inflow=tracked --set domain.outflow=behind_front --set domain.outflow_distance_um=250
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IGNIS = os.path.join(ROOT, "build", "ignis")
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]


def deck_sets(dim, res, t_end, mode):
    sets = [f"resolution.d_over_dx={res}", f"resolution.mode={mode}", f"time.end_us={t_end}",
            "output.snapshots=false", "output.checkpoint_interval_s=0"]
    if dim == 3:
        sets += ["scene.kind=flyer_3d", "domain.symmetry=quarter", "pellet.width_mm=0.6",
                 "pellet.length_mm=0.4", "gauges.positions_mm=[0.02,0.1,0.2,0.3]"]
    return sets


def run(prefix, threads, sets, out, deck):
    cmd = prefix + [IGNIS, "run", os.path.join(ROOT, deck), "--out", out,
                    "--overwrite", "--set", f"threads={threads}"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def gauges(run_dir):
    values = []
    with open(os.path.join(run_dir, "gauges.csv")) as f:
        next(f)
        for line in f:
            values += [float(v) for v in line.split(",")[1:] if v.strip() and v.strip() != "nan"]
    return values


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--res", type=float, default=15)
    ap.add_argument("--t-end", type=float, default=0.1)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--mode", default="standard")
    ap.add_argument("--deck", default="examples/2d/flyer_width.toml")
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    sets = deck_sets(a.dim, a.res, a.t_end, a.mode) + a.set
    stem = os.path.splitext(os.path.basename(a.deck))[0]
    tag = f"{a.dim}d_{a.mode}" + ("" if stem == "flyer_width" else f"_{stem}" + ("_open" if a.set else ""))
    out = os.path.join(ROOT, "bench", "out", "mpi")
    os.makedirs(out, exist_ok=True)
    variants = [("serial, 1 thread", [], 1, "serial_1"), ("serial, 2 threads (OpenMP)", [], 2, "openmp_2"),
                ("2 ranks x 1 thread (MPI)", MPIRUN + ["-np", "2"], 1, "mpi_2")]
    walls = {name: [] for name, _, _, _ in variants}
    last = {}
    for _ in range(a.repeat):  # interleaved, so that the machine's drift hits all alike
        for name, prefix, threads, slug in variants:
            s = run(prefix, threads, sets, os.path.join(out, f"{tag}_{slug}"), a.deck)
            walls[name].append(s["wall_s"])
            last[name] = s
    base = statistics.median(walls[variants[0][0]])
    first = last[variants[0][0]]
    print(f"{a.dim}D {os.path.basename(a.deck)}, d/dx = {a.res:g}, mode {a.mode}, t_end = {a.t_end} us, "
          f"{first['particles']['initial']} particles, {first['steps']} steps, {first['neighbours_mean']:.1f} "
          f"neighbours, median of {a.repeat}")
    print(f"| run | wall (s) | speed-up | particle-steps | largest gauge difference from serial (GPa) |")
    print(f"|---|---:|---:|---:|---:|")
    serial_gauges = gauges(os.path.join(out, f"{tag}_{variants[0][3]}"))
    for name, _, _, slug in variants:
        w = statistics.median(walls[name])
        diff = max(abs(x - y) for x, y in zip(serial_gauges, gauges(os.path.join(out, f"{tag}_{slug}"))))
        print(f"| {name} | {w:.2f} | {base / w:.2f} | {last[name]['particle_steps']:.4g} | {diff:.2e} |")
    if "open_domain" in first:
        print()
        print("| moving domain | releases | cuts | particles at the end | ledger closure (momentum, energy) |")
        print("|---|---:|---:|---:|---|")
        for name, _, _, _ in variants:
            d = last[name]["open_domain"]
            print(f"| {name} | {d['releases']:.0f} | {d['cuts']:.0f} | {last[name]['particles']['final']} | "
                  f"{d['closure']['momentum']:.1e}, {d['closure']['energy']:.1e} |")
    par = last[variants[2][0]].get("parallel")
    if par:
        print()
        print("| 2 ranks: per step | |")
        print("|---|---:|")
        for k in ["migrations", "repartitions", "halo_per_evaluation_mean", "bytes_sent_per_step",
                  "particles_per_rank_max", "particles_per_rank_min"]:
            print(f"| {k} | {par[k]:.6g} |")
        # What the halo's size predicts: two full copies a step (the fill before the
        # evaluation, the refill after the kick) and the time-centred velocity twice.
        sent = par["bytes_sent_per_step"] / par["halo_per_evaluation_mean"]
        print(f"| bytes per halo particle per step | {sent:.0f} |")
    json.dump({"walls": walls, "parallel": par}, open(os.path.join(out, f"scaling_{tag}.json"), "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
