#!/usr/bin/env bash
# On the NVIDIA machine (shared/GPU.md): the GPU test suite, then `afterglow bench` of the demo at
# 1920×1080 for the anti-aliasing choices, ambient occlusion (GTAO full and half resolution,
# SSAO), the finishing effects (fog, chromatic aberration, the fused grading+vignette+film_grain
# pass, lens dirt), the quality presets, and depth of field and motion blur (scenes/camera-effects.json,
# orbiting), all in one run (same card, same
# clocks), then one before/after round of the default chain against an earlier build (the cost of
# what changed in the scene passes). Carry `.gl`, `.gpu.tar.xz` (tools/gpu-bundle.sh) and
# `.gpu-before.tar.xz` (see tools/gpu-before-after.sh). Reports land in $OUT.
set -uo pipefail
source tools/gpu-bench-common.sh
gpu_setup
gpu_link_build
[ -f .gpu-before.tar.xz ] && tar -xJf .gpu-before.tar.xz
# CAMERA_ONLY=1: the GPU tests of the camera effects and their benches alone (a short lease).
if [ ! -x .gpu/bin/afterglow_tests ]; then
  echo "no test executable in the bundle (tools/gpu-bundle.sh --bench-only)" > "$OUT/tests.txt"
elif [ -n "${CAMERA_ONLY:-}" ]; then
  timeout 200 .gpu/bin/afterglow_tests --gtest_brief=1 --gtest_filter='*Dof*:MotionBlur*:LensReference*' > "$OUT/tests.txt" 2>&1
else
  timeout 300 .gpu/bin/afterglow_tests --gtest_brief=1 > "$OUT/tests.txt" 2>&1
fi
echo "tests rc $?: $(tail -3 "$OUT/tests.txt" | tr '\n' ' ')"
ARGS=$BENCH_ARGS
BENCH_SHOW='taa|smaa|fxaa|ao\.|fog|chromatic|grading|vignette|film_grain|tonemap|bloom.composite' BENCH_LINES=14
[ -n "${CAMERA_ONLY:-}" ] || {
bench default
bench ao_off --set render.aa=none --set post.ao.enabled=false
bench ao_gtao --set render.aa=none --set post.ao.enabled=true
bench ao_gtao_half --set render.aa=none --set post.ao.enabled=true --set post.ao.half_resolution=true
bench ao_ssao --set render.aa=none --set post.ao.enabled=true --set post.ao.variant=ssao
FINISH="--set post.fog.enabled=true --set post.chromatic_aberration.enabled=true --set post.grading.enabled=true
  --set post.grading.lut=scenes/looks/teal-orange.cube --set post.vignette.enabled=true --set post.film_grain.enabled=true
  --set post.bloom.dirt_intensity=10"
bench finishing_off --set render.aa=none
# shellcheck disable=SC2086
bench finishing --set render.aa=none $FINISH
bench ao_gtao_taa --set render.aa=none --set post.ao.enabled=true --set post.aa=taa
bench taa --set post.aa=taa
bench taa_msaa --set post.aa=taa --set render.aa=msaa
bench taa_half --set post.aa=taa --set render.resolution_scale=0.5
bench taa_3q --set post.aa=taa --set render.resolution_scale=0.75
$AG effects --names | tr " " "\n" | grep -qx smaa && bench smaa --set post.aa=smaa
for p in low medium high ultra; do bench "preset_$p" --preset "$p"; done
}
# Depth of field and motion blur on their scene, the camera orbiting 1° a frame (motion to blur).
CAM="scenes/camera-effects.json --resolutions ${RESOLUTION:-1920x1080} --frames ${FRAMES:-200} --warmup 20 --no-variants --no-scaling --orbit 1"
camera_bench() { BENCH_ARGS=$CAM BENCH_SHOW='dof|motion_blur|floor' bench "$@"; }
camera_bench camera_off --set post.dof.enabled=false --set post.motion_blur.enabled=false
camera_bench dof_gather --set post.motion_blur.enabled=false
camera_bench dof_gaussian --set post.motion_blur.enabled=false --set post.dof.variant=gaussian
camera_bench motion_blur_reconstruction --set post.dof.enabled=false
camera_bench motion_blur_simple --set post.dof.enabled=false --set post.motion_blur.variant=simple
if [ -d .gpu-before ]; then
  for i in 1 2; do
    AFTERGLOW_SHADERS=$PWD/.gpu-before/shaders .gpu-before/bin/afterglow bench $ARGS -o "$OUT/before_$i.json" | grep -E "frame GPU" | head -2
    $AG bench $ARGS -o "$OUT/after_$i.json" | grep -E "frame GPU" | head -2
  done
fi
