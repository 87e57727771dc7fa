#!/usr/bin/env bash
# Merges a sweep's shards into OUT/sweep.json and writes OUT/report.html; submitted by
# tools/slurm/submit_sweep.sh to run after every array task succeeded (--dependency=afterok).
#   sbatch --dependency=afterok:ARRAY_JOB_ID tools/slurm/merge.sbatch SWEEP.yaml OUT
#SBATCH --job-name=vtrbench-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: merge.sbatch SWEEP.yaml OUT" >&2; exit 2; }
vtrbench=${VTRB_CLI:-vtrbench}
"$vtrbench" sweep "$1" --out "$2" --merge
if [ "${VTRB_SLURM_REPORT:-1}" = 1 ]; then
  "$vtrbench" report "$2"
fi
