#!/usr/bin/env bash
# One shard of a vtrbench sweep, as one task of a Slurm job array. Submit with
# tools/slurm/submit_sweep.sh (array plus the dependent merge job), or by hand:
#   sbatch --array=0-$((N-1)) tools/slurm/sweep.sbatch SWEEP.yaml OUT N [JOBS]
# Task I runs `vtrbench sweep SWEEP.yaml --out OUT --shard I/N --jobs JOBS` (runs i % N == I).
# OUT must be on a file system that every node sees. A task that is killed or requeued loses no
# finished run: rerunning it skips them. $VTRB_CLI names the binary (default: vtrbench on PATH).
#SBATCH --job-name=vtrbench-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: sweep.sbatch SWEEP.yaml OUT SHARDS [JOBS]" >&2; exit 2; }
sweep=$1
out=$2
shards=$3
jobs=${4:-${SLURM_CPUS_PER_TASK:-1}}
index=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-$((shards - 1))}
echo "vtrbench sweep shard $index/$shards on $(hostname), $jobs jobs"
exec "${VTRB_CLI:-vtrbench}" sweep "$sweep" --out "$out" --shard "$index/$shards" --jobs "$jobs"
