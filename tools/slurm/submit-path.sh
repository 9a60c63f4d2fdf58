#!/usr/bin/env bash
# Submits a camera-path render as a Slurm job array, one task per range of frames, and the
# ffmpeg encode as a job that runs once every task has succeeded. Prints the two job ids.
#   submit-path.sh [-n N] [-o OUT] [--only LIST] -- SCENE PATH.json [render options]
#     frames go to OUT/frames, the video to OUT/path.mp4 (OUT default: path-slurm)
# AFTERGLOW_SBATCH / AFTERGLOW_SBATCH_MERGE: as for submit-study.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=4 out=path-slurm only=""
while [ $# -gt 0 ]; do
  case "$1" in
    -n) n=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "error: $1: unknown option (usage: submit-path.sh [-n N] [-o OUT] [--only LIST] -- SCENE PATH.json [render options])" >&2; exit 2 ;;
  esac
done
[ $# -ge 2 ] || { echo "error: give SCENE and PATH.json after --" >&2; exit 2; }
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "error: -n $n: expected a number of shards >= 1" >&2; exit 2; }
mkdir -p "$out/logs"
read -r -a shard_opts <<< "${AFTERGLOW_SBATCH---gres=gpu:1}"
read -r -a merge_opts <<< "${AFTERGLOW_SBATCH_MERGE-}"
array=$(sbatch --parsable --array="${only:-0-$((n - 1))}" --output="$out/logs/shard-%a.out" \
  "${shard_opts[@]}" "$here/path-shard.sbatch" "$n" "$out/frames" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$out/logs/merge-%j.out" \
  "${merge_opts[@]}" "$here/path-merge.sbatch" "$out/frames" "$out/path.mp4")
echo "frames: job $array (array ${only:-0-$((n - 1))} of $n), video: job ${merge%%;*} -> $out/path.mp4"
