#!/usr/bin/env bash
# On the NVIDIA machine (shared/GPU.md): the planar reflection's cost (render/planar_reflection.h)
# in one run (same card, same clocks): `afterglow bench` of the demo at 1920×1080 with SSR (hiz)
# alone after the scene passes, the planar reflection at full and half size and off, and the
# whole default frame with and without it.
# Carry `.gl` and `.gpu.tar.xz` (tools/gpu-bundle.sh --bench-only). Reports land in $OUT.
set -uo pipefail
for f in .gl/*.deb; do dpkg -x "$f" /; done; ldconfig
export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
tar -xJf .gpu.tar.xz && cp -r .gpu/assets/usr /
export LD_LIBRARY_PATH=$PWD/.gpu/lib
AG=.gpu/bin/afterglow
ARGS="demo --resolutions ${RESOLUTION:-1920x1080} --frames ${FRAMES:-200} --warmup 20 --no-variants --no-scaling"
bench() {  # name, then --set arguments
  local name=$1; shift
  # shellcheck disable=SC2086
  $AG bench $ARGS "$@" -o "$OUT/bench_$name.json" > "$OUT/bench_$name.txt" 2>&1
  echo "$name: $(grep -E 'frame GPU' "$OUT/bench_$name.txt" | head -1)"
  grep -E 'ssr|back_depth|planar|^ *(gbuffer|lighting)' "$OUT/bench_$name.txt" | head -12
}
SSR="--effects ssr --set post.ssr.variant=hiz"
# shellcheck disable=SC2086
{
bench planar_ssr $SSR
bench planar_half_ssr $SSR --set render.planar_scale=0.5
bench planar_64_ssr $SSR --set render.planar_samples=64
bench planar_16_ssr $SSR --set render.planar_samples=16
bench no_planar_ssr $SSR --set render.planar_reflection=false
bench planar_default
bench no_planar_default --set render.planar_reflection=false
bench planar_taa --set render.aa=none --set post.aa=taa
bench no_planar_taa --set render.aa=none --set post.aa=taa --set render.planar_reflection=false
}
