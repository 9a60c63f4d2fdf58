#!/usr/bin/env bash
# Measures docs/quality-presets.md's table: each preset's frame time (bench, 640×360) and its loss
# against a reference (the demo supersampled 4×4 with ultra's settings and no image-space
# anti-aliasing), as the mean |difference| of the display values, of 255. Prints the table rows;
# images and bench reports land in out/presets/. Run it with nothing else heavy running.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/release/afterglow
dir=out/presets
mkdir -p $dir
$exe render demo --preset ultra --set render.aa=ssaa --set render.ssaa_factor=4 --set post.aa=none \
  --width 320 --height 180 -o $dir/reference.png
mean_abs() {  # the mean |a - b| over every channel of two PNGs of one size, of 255
  python3 - "$1" "$2" <<'EOF'
import subprocess, sys
def rgb(p):
    return subprocess.run(["ffmpeg", "-v", "error", "-i", p, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                          check=True, capture_output=True).stdout
a, b = rgb(sys.argv[1]), rgb(sys.argv[2])
assert len(a) == len(b), "sizes differ"
print(f"{sum(abs(x - y) for x, y in zip(a, b)) / len(a):.2f}")
EOF
}
echo "| preset | frame (lavapipe, 640×360) | error vs the reference (of 255) |"
echo "|---|---|---|"
for p in low medium high ultra; do
  $exe render demo --preset $p --width 320 --height 180 --frames 16 -o $dir/$p.png
  $exe bench demo --preset $p --resolutions 640x360 --frames 20 --warmup 3 --no-variants --no-scaling \
    -o $dir/bench-$p.json > $dir/bench-$p.txt
  ms=$(python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(f\"{r['resolutions'][0]['frame']['gpu_ms']['median']:.1f}\")" $dir/bench-$p.json)
  echo "| \`$p\` | $ms ms | $(mean_abs $dir/$p.png $dir/reference.png) |"
done
