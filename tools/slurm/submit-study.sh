#!/usr/bin/env bash
# Submits the study as a Slurm job array, one task per shard, and its merge as a job that runs
# once every task has succeeded (--dependency=afterok). Prints the two job ids.
#   submit-study.sh [-n N] [-o OUT] [--only LIST] -- SCENE… [study options]
#     -n N         shards (default 4)            -o OUT   output folder (default study-slurm)
#     --only LIST  submit only these shards (e.g. 2 or 1,3) and the merge again: after a task
#                  failed or was killed, resubmit just what is missing
# AFTERGLOW_SBATCH: sbatch options for the shards (default --gres=gpu:1; set your partition
# and time here, e.g. "--partition=gpu --gres=gpu:1 --time=01:00:00"; "" for none).
# AFTERGLOW_SBATCH_MERGE: for the merge, which needs no GPU (default none).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=4 out=study-slurm only=""
while [ $# -gt 0 ]; do
  case "$1" in
    -n) n=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "error: $1: unknown option (usage: submit-study.sh [-n N] [-o OUT] [--only LIST] -- SCENE… [study options])" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "error: no scene given after --" >&2; exit 2; }
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "error: -n $n: expected a number of shards >= 1" >&2; exit 2; }
mkdir -p "$out/logs"
read -r -a shard_opts <<< "${AFTERGLOW_SBATCH---gres=gpu:1}"
read -r -a merge_opts <<< "${AFTERGLOW_SBATCH_MERGE-}"
array=$(sbatch --parsable --array="${only:-0-$((n - 1))}" --output="$out/logs/shard-%a.out" \
  "${shard_opts[@]}" "$here/study-shard.sbatch" "$n" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$out/logs/merge-%j.out" \
  "${merge_opts[@]}" "$here/study-merge.sbatch" "$out")
echo "shards: job $array (array ${only:-0-$((n - 1))} of $n), merge: job ${merge%%;*} -> $out/report"
