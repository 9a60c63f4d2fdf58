#!/usr/bin/env bash
# One task of a camera-path render's job array: the $SLURM_ARRAY_TASK_ID-th of N ranges of the
# path's frames, into FRAMES (frame_00000.png … keep their numbers in the whole path), then a
# note shard_<i>_of_<N>.json that says the range is complete.
#   sbatch --array=0-$((N-1)) path-shard.sbatch N FRAMES SCENE PATH.json [render options]
#SBATCH --job-name=afterglow-path
#SBATCH --output=afterglow-path-%A_%a.out
set -euo pipefail
n=${1:?N}; frames=${2:?FRAMES}; scene=${3:?SCENE}; path=${4:?PATH}; shift 4
exec "${AFTERGLOW:-afterglow}" render "$scene" --camera-path "$path" --frames-dir "$frames" --shard "$SLURM_ARRAY_TASK_ID/$n" "$@"
