#!/bin/bash
# A critical-velocity search on a Slurm cluster: one `ignis sweep --critical` in one
# allocation, every case an MPI job step (`srun`) on its own R ranks, K cases at once.
#
#   sbatch examples/slurm/critical_velocity.sh                 # from the repository root
#   DECK=examples/3d/flyer_3d.toml RANKS_PER_CASE=128 sbatch examples/slurm/critical_velocity.sh
#
# Sizing K and R. The allocation below has N = nodes x ntasks-per-node = 4 x 64 = 256 tasks,
# one core each. A case runs on R = RANKS_PER_CASE ranks and the sweep runs K = N / R cases at
# once (--jobs K), so that K x R = N and no core idles while a round runs.
#   - K is also the number of points each bisection round runs: a round shrinks the bracket
#     by K + 1, so the search takes about log((hi - lo) / tol) / log(K + 1) rounds, plus one
#     for lo and hi (run together) and ceil(4 / K) for the 4 check runs beside the bracket.
#   - R sets how long one round takes: a case on R ranks. Doubling K saves rounds only
#     logarithmically but halves R, so choose R first: the most ranks at which one run of the
#     deck still scales well (time two or three `srun -n R ignis run` of it; `ignis info DECK`
#     gives its particles), then K = N / R. K >= 2 keeps lo and hi in one round.
#   - Keep R a divisor or a multiple of the tasks per node, so that cases do not share nodes
#     unevenly.
# The memory check a sweep makes on its own machine is skipped with a launcher (the cases run
# on other nodes); every case's `ignis run` still refuses, exit 3, what its ranks cannot hold.
#
# Time limit: the batch shell gets SIGTERM 5 minutes before it (--signal=B:TERM@300 below,
# the sweep is the batch shell through `exec`). The sweep then sends SIGTERM to its running
# srun steps, srun forwards it to their ranks, and the sweep waits for them, writes sweep.csv
# and critical.json ("interrupted": true) and exits 2. Submitting the same script again (the
# same DECK, OUT and range) resumes the sweep: finished cases are kept, interrupted ones run
# again. The launcher is not part of the sweep's identity, so a resubmission with another R
# or K resumes the same sweep.
#
#SBATCH --job-name=ignis-critical
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=64
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --signal=B:TERM@300
#SBATCH --output=%x-%j.out

set -euo pipefail

IGNIS=${IGNIS:-$PWD/build/ignis}  # on a file system the compute nodes share
DECK=${DECK:-examples/2d/flyer_width.toml}
OUT=${OUT:-runs/critical_$(basename "$DECK" .toml)}
KEY=${KEY:-flyer.velocity_km_s}
RANGE=${RANGE:-2.0:4.0}  # lo must fail and hi pass the criterion
TOL=${TOL:-0.02}
RANKS_PER_CASE=${RANKS_PER_CASE:-64}  # R

TASKS=${SLURM_NTASKS:?run this script with sbatch}
if ((TASKS % RANKS_PER_CASE != 0)); then
  echo "critical_velocity.sh: $TASKS tasks are not a multiple of RANKS_PER_CASE=$RANKS_PER_CASE" >&2
  exit 64
fi
JOBS=$((TASKS / RANKS_PER_CASE))  # K

# One thread per rank (ignis's own threads are the deck's `threads` key, 1 by default);
# OMP_NUM_THREADS=1 keeps any other OpenMP code from oversubscribing the cores.
export OMP_NUM_THREADS=1

exec "$IGNIS" sweep "$DECK" --critical "$KEY=$RANGE" --tol "$TOL" --jobs "$JOBS" \
  --launcher "srun -n $RANKS_PER_CASE --exclusive --cpu-bind=cores" \
  --set output.snapshots=false --out "$OUT"
