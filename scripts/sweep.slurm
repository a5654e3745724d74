#!/bin/bash
# A vbi sweep as a Slurm job array: one shard per array task, into a shared folder; merge afterwards
# with `vbi sweep merge study` (or submit that as a job depending on this one: --dependency=afterok).
#   sbatch --array=1-16 scripts/sweep.slurm scenarios/virm6-coach-25m.toml speeds 50:300:1 study
# A shard that fails or is killed is simply resubmitted: the cases it wrote are skipped. The array's
# indices must be 1..N without gaps (the shard is TASK_ID/TASK_COUNT).
#SBATCH --job-name=vbi-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail
scenario=$1 parameter=$2 values=$3 out=$4
vbi=${VBI:-target/release/vbi}
"$vbi" sweep "$scenario" "--$parameter" "$values" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --out "$out" --quiet
