#!/usr/bin/env bash
# On the NVIDIA machine (shared/GPU.md): the planar reflection's cost (render/planar_reflection.h)
# in one run (same card, same clocks): `afterglow bench` of the demo at 1920×1080 with SSR (hiz)
# alone after the scene passes, the planar reflection at full and half size and off, and the
# whole default frame with and without it.
# Carry `.gl` and `.gpu.tar.xz` (tools/gpu-bundle.sh --bench-only). Reports land in $OUT.
set -uo pipefail
source tools/gpu-bench-common.sh
gpu_setup
BENCH_SHOW='ssr|back_depth|planar|^ *(gbuffer|lighting)'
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
