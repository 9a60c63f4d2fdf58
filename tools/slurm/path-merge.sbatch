#!/usr/bin/env bash
# A camera-path render's merge: checks that every shard's note and every frame is in FRAMES,
# then encodes them with ffmpeg (H.264) to VIDEO (written to a temporary name, then renamed).
#   sbatch --dependency=afterok:ARRAY_JOB path-merge.sbatch FRAMES VIDEO   (or run it directly)
#SBATCH --job-name=afterglow-path-merge
#SBATCH --output=afterglow-path-merge-%j.out
set -euo pipefail
frames=${1:?FRAMES}; video=${2:?VIDEO}
shopt -s nullglob
notes=("$frames"/shard_*_of_*.json)
[ ${#notes[@]} -gt 0 ] || { echo "error: $frames: no shard has finished (no shard_<i>_of_<N>.json)" >&2; exit 1; }
field() { sed -n "s/.*\"$2\": *\([0-9.]*\).*/\1/p" "$1"; }
n=${notes[0]##*_of_}; n=${n%.json}
total=$(field "${notes[0]}" frames); fps=$(field "${notes[0]}" fps)
missing=()
for ((i = 0; i < n; i++)); do [ -f "$frames/shard_${i}_of_${n}.json" ] || missing+=("$i"); done
[ ${#missing[@]} -eq 0 ] || { echo "error: $frames: missing shard(s) ${missing[*]} of $n: resubmit them (submit-path.sh --only $(IFS=,; echo "${missing[*]}"))" >&2; exit 1; }
for ((f = 0; f < total; f++)); do
  [ -f "$(printf '%s/frame_%05d.png' "$frames" "$f")" ] || { echo "error: $frames: frame $f of $total is missing" >&2; exit 1; }
done
tmp="$video.tmp.mp4"
# yuv420p needs even sides: an odd one gets a row or column of padding.
ffmpeg -loglevel error -y -framerate "$fps" -i "$frames/frame_%05d.png" -frames:v "$total" \
  -vf "pad=ceil(iw/2)*2:ceil(ih/2)*2" -c:v libx264 -pix_fmt yuv420p "$tmp"
mv "$tmp" "$video"
echo "encoded $total frames at $fps fps to $video"
