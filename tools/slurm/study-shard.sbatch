#!/usr/bin/env bash
# One task of the study's job array: shard $SLURM_ARRAY_TASK_ID of N, written atomically to
# OUT/shards/$SLURM_ARRAY_TASK_ID (a killed task leaves none; resubmit that index).
#   sbatch --array=0-$((N-1)) study-shard.sbatch N OUT SCENE… [study options]
# submit-study.sh submits it with the merge; AFTERGLOW names the executable (default: on PATH).
#SBATCH --job-name=afterglow-study
#SBATCH --output=afterglow-study-%A_%a.out
set -euo pipefail
n=${1:?N}; out=${2:?OUT}; shift 2
exec "${AFTERGLOW:-afterglow}" study "$@" --shard "$SLURM_ARRAY_TASK_ID/$n" -o "$out/shards/$SLURM_ARRAY_TASK_ID"
