#!/bin/bash
# One large distributed run: `srun ignis run DECK --out DIR` on the whole allocation,
# continued from its checkpoint after a time limit.
#
#   sbatch examples/slurm/run.sh                               # from the repository root
#   DECK=examples/3d/flyer_3d.toml OUT=runs/w800 sbatch examples/slurm/run.sh
#
# Restart after a time limit: Slurm sends SIGTERM to the ranks 5 minutes before the limit
# (--signal=TERM@300 below; without B: the job steps get it, not this shell). `ignis run`
# then ends after the current step, writes summary.json with "exit": "interrupted" and its
# checkpoint, DIR/checkpoint.bin, and exits 2. When the run left that checkpoint, this script
# submits itself again (at most MAX_JOBS jobs in all), and the next job, finding it, runs
# `ignis run DECK --restart DIR` with the same deck and --sets, which continues the run where
# it stopped; without a checkpoint it does not resubmit. A run that ends ok removes its
# checkpoint, and a submission into a finished run does nothing. (`ignis run --help`: --out
# and --restart exclude each other; --restart DIR is the run directory itself.)
#
#SBATCH --job-name=ignis-run
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=%x-%j.out

set -uo pipefail

IGNIS=${IGNIS:-$PWD/build/ignis}  # on a file system the compute nodes share
DECK=${DECK:-examples/3d/flyer_3d.toml}
OUT=${OUT:-runs/$(basename "$DECK" .toml)}
MAX_JOBS=${MAX_JOBS:-10}
JOB_NUMBER=${JOB_NUMBER:-1}

# OpenMP threads per rank: ignis takes them from the deck's `threads` key (the same on every
# submission, as a restart needs), so both follow --cpus-per-task; with more than 1, raise
# --cpus-per-task and lower --ntasks-per-node to keep one thread per core.
THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_NUM_THREADS=$THREADS
SETS=(--set "threads=$THREADS")

summary_exit() { sed -n 's/.*"exit": *"\([a-z_]*\)".*/\1/p' "$OUT/summary.json" 2>/dev/null | head -n 1; }

if [[ -f "$OUT/checkpoint.bin" ]]; then
  srun --cpu-bind=cores "$IGNIS" run "$DECK" "${SETS[@]}" --restart "$OUT"
elif [[ "$(summary_exit)" == ok ]]; then
  echo "run.sh: $OUT has finished (exit ok); nothing to do"
  exit 0
else
  srun --cpu-bind=cores "$IGNIS" run "$DECK" "${SETS[@]}" --out "$OUT"
fi
code=$?

if [[ "$(summary_exit)" == interrupted && -f "$OUT/checkpoint.bin" ]]; then
  if ((JOB_NUMBER < MAX_JOBS)); then
    # $0 is Slurm's copy of this script; the variables above travel with --export.
    sbatch --export=ALL,JOB_NUMBER=$((JOB_NUMBER + 1)),DECK="$DECK",OUT="$OUT",IGNIS="$IGNIS" "$0"
  else
    echo "run.sh: interrupted after $MAX_JOBS jobs; resubmit to continue from $OUT/checkpoint.bin" >&2
  fi
fi
exit $code
