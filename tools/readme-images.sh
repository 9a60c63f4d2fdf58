#!/usr/bin/env bash
# Renders the README's pictures: the demo at 1280×720, the strip of each effect off/on, and the
# ambient-occlusion strip of scenes/ao-corner.json (off, SSAO, GTAO, ray traced; and the maps).
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/release/afterglow
mkdir -p docs/img
$exe render demo --width 1280 --height 720 -o docs/img/demo.png
# TAA alone is one unaccumulated frame: no picture of it (the study's temporal part shows it).
# The finishing effects are off in the demo and some are the identity at their defaults: their
# strip below shows each with settings that make it visible, on top of the demo's own chain.
finishing="fog|chromatic_aberration|grading|vignette|film_grain"
# Depth of field and motion blur have their own strip below (motion needs two frames).
for fx in none $($exe effects --names | tr " " "\n" | grep -vxE "taa|dof|motion_blur|$finishing") all; do
  $exe render demo --width 320 --height 180 --effects "$fx" -o "docs/img/fx-$fx.png"
done
look() { $exe render demo --width 320 --height 180 "$@"; }
look -o docs/img/finish-demo.png
look --set post.fog.enabled=true --set post.fog.density=0.15 --set post.fog.color_mode=environment -o docs/img/finish-fog.png
look --set post.chromatic_aberration.enabled=true --set post.chromatic_aberration.amount=8 -o docs/img/finish-chromatic_aberration.png
grade=(--set post.grading.enabled=true --set post.grading.temperature=7500 --set post.grading.lut=scenes/looks/teal-orange.cube)
look "${grade[@]}" -o docs/img/finish-grading.png
look --set post.vignette.enabled=true --set post.vignette.intensity=0.7 -o docs/img/finish-vignette.png
look --set post.film_grain.enabled=true --set post.film_grain.intensity=0.05 -o docs/img/finish-film_grain.png
look --set post.bloom.dirt_intensity=40 -o docs/img/finish-lens_dirt.png
ao=scenes/ao-corner.json
$exe render $ao --width 480 --height 270 --set post.ao.enabled=false -o docs/img/ao-off.png
$exe render $ao --width 480 --height 270 --set post.ao.variant=ssao -o docs/img/ao-ssao.png
$exe render $ao --width 480 --height 270 -o docs/img/ao-gtao.png
$exe render $ao --width 480 --height 270 --ao-rays 1024 -o docs/img/ao-ray-traced.png
$exe render $ao --width 480 --height 270 --set post.ao.variant=ssao --debug-view ao.visibility -o docs/img/ao-ssao-map.png
$exe render $ao --width 480 --height 270 --debug-view ao.visibility -o docs/img/ao-gtao-map.png
$exe render $ao --width 480 --height 270 --ao-rays 1024 --debug-view ao.given -o docs/img/ao-ray-traced-map.png
# The camera effects on scenes/camera-effects.json, each against its accumulation truth (256
# renders; its PNG is the display encoding the study uses, ACES fitted at exposure 0, as the
# tone mapper's default here). Motion: the second of two frames 1/60 s apart at 0.5 s.
cam=scenes/camera-effects.json
shot() { $exe render $cam --width 320 --height 180 "$@"; }
shot --effects tonemap -o docs/img/dof-off.png
shot --effects dof,tonemap --set post.dof.variant=gaussian -o docs/img/dof-gaussian.png
shot --effects dof,tonemap --set post.dof.variant=gather -o docs/img/dof-gather.png
shot --effects dof,tonemap --accumulate 256 -o docs/img/dof-accumulated.png
motion=(--frames 2 --fps 60 --time 0.5)
shot "${motion[@]}" --effects tonemap -o docs/img/motion-off.png
shot "${motion[@]}" --effects motion_blur,tonemap --set post.motion_blur.variant=simple -o docs/img/motion-simple.png
shot "${motion[@]}" --effects motion_blur,tonemap --set post.motion_blur.variant=reconstruction -o docs/img/motion-reconstruction.png
shot "${motion[@]}" --effects motion_blur,tonemap --accumulate 256 -o docs/img/motion-accumulated.png
