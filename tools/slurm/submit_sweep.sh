#!/usr/bin/env bash
# Submits a vtrbench sweep to Slurm: a job array of SHARDS tasks (one shard each) and a merge job
# that runs when all of them succeeded. Prints "ARRAY_JOB_ID MERGE_JOB_ID".
#   tools/slurm/submit_sweep.sh SWEEP.yaml OUT SHARDS [JOBS_PER_TASK] [-- extra sbatch options]
# $VTRB_CLI (default: vtrbench on PATH) is passed to the jobs (sbatch exports the environment).
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: submit_sweep.sh SWEEP.yaml OUT SHARDS [JOBS] [-- sbatch options]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
sweep=$(realpath "$1")
out=$(realpath -m "$2")
shards=$3
jobs=${4:-1}
shift $(( $# >= 4 ? 4 : 3 ))
[ "${1:-}" = "--" ] && shift
mkdir -p "$out/slurm"
array=$(sbatch --parsable --array=0-$((shards - 1)) --cpus-per-task="$jobs" \
  --output="$out/slurm/shard-%a.out" "$@" "$here/sweep.sbatch" "$sweep" "$out" "$shards" "$jobs")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --output="$out/slurm/merge.out" "$@" \
  "$here/merge.sbatch" "$sweep" "$out")
merge=${merge%%;*}
echo "$array $merge"
