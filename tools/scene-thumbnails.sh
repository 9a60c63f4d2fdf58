#!/usr/bin/env bash
# Renders every camera of every scene in scenes/ to scenes/thumbnails/<scene>-<camera>.png with
# the scene's own post chain (what `afterglow render` gives), for scenes/README.md.
#   tools/scene-thumbnails.sh [WIDTHxHEIGHT]   (default 320x180; run from anywhere)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-320x180}
exe=build/release/afterglow
[ -x "$exe" ] || { echo "error: $exe: not built (cmake --build build/release)"; exit 1; }
mkdir -p scenes/thumbnails
for scene in scenes/*.json; do
  name=$(basename "$scene" .json)
  # The cameras' names, in order, from the file ("camera" first, then "cameras").
  mapfile -t cameras < <(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
names = ([d["camera"].get("name", "cam0")] if "camera" in d else [])
names += [c.get("name", "cam%d" % (len(names) + i)) for i, c in enumerate(d.get("cameras", []))]
print("\n".join(names or ["cam0"]))' "$scene")
  for cam in "${cameras[@]}"; do
    out="scenes/thumbnails/$name-$cam.png"
    "$exe" render "$scene" --camera "$cam" --width "${size%x*}" --height "${size#*x}" --time "${TIME:-0}" -o "$out" >/dev/null
    echo "$out"
  done
done
