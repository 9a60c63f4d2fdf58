#!/usr/bin/env bash
# Renders the README's pictures: the demo at 1280×720, the strip of each effect off/on, and the
# ambient-occlusion strip of scenes/ao-corner.json (off, SSAO, GTAO, ray traced; and the maps).
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/release/afterglow
mkdir -p docs/img
$exe render demo --width 1280 --height 720 -o docs/img/demo.png
# TAA alone is one unaccumulated frame: no picture of it (the study's temporal part shows it).
for fx in none $($exe effects --names | tr " " "\n" | grep -vx taa) all; do
  $exe render demo --width 320 --height 180 --effects "$fx" -o "docs/img/fx-$fx.png"
done
ao=scenes/ao-corner.json
$exe render $ao --width 480 --height 270 --set post.ao.enabled=false -o docs/img/ao-off.png
$exe render $ao --width 480 --height 270 --set post.ao.variant=ssao -o docs/img/ao-ssao.png
$exe render $ao --width 480 --height 270 -o docs/img/ao-gtao.png
$exe render $ao --width 480 --height 270 --ao-rays 1024 -o docs/img/ao-ray-traced.png
$exe render $ao --width 480 --height 270 --set post.ao.variant=ssao --debug-view ao.visibility -o docs/img/ao-ssao-map.png
$exe render $ao --width 480 --height 270 --debug-view ao.visibility -o docs/img/ao-gtao-map.png
$exe render $ao --width 480 --height 270 --ao-rays 1024 --debug-view ao.given -o docs/img/ao-ray-traced-map.png
