#!/usr/bin/env bash
# Renders the README's pictures: the demo at 1280×720 and the strip of each effect off/on.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/release/afterglow
mkdir -p docs/img
$exe render demo --width 1280 --height 720 -o docs/img/demo.png
# TAA alone is one unaccumulated frame: no picture of it (the study's temporal part shows it).
for fx in none $($exe effects --names | grep -vx taa) all; do
  $exe render demo --width 320 --height 180 --effects "$fx" -o "docs/img/fx-$fx.png"
done
