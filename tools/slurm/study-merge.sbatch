#!/usr/bin/env bash
# The study's merge: every shard under OUT/shards into the report OUT/report (index.html,
# results.json, results.csv). It refuses missing, duplicated or mismatched shards, naming them.
#   sbatch --dependency=afterok:ARRAY_JOB study-merge.sbatch OUT
#SBATCH --job-name=afterglow-study-merge
#SBATCH --output=afterglow-study-merge-%j.out
set -euo pipefail
out=${1:?OUT}
exec "${AFTERGLOW:-afterglow}" study merge "$out"/shards/* -o "$out/report"
