#!/usr/bin/env bash
# On the NVIDIA machine (shared/GPU.md): the reflection tracer's variants in one run (same card,
# same clocks): `afterglow bench` of the demo at 1920×1080 with SSR alone after the scene passes,
# each variant at the same maximum distance (30 view units; the linear march's 0.05-unit steps
# need 600 of them to reach it), glossy on and off, cone and stochastic, and the whole frame with hiz as the default.
# Carry `.gl` and `.gpu.tar.xz` (tools/gpu-bundle.sh --bench-only). Reports land in $OUT.
set -uo pipefail
source tools/gpu-bench-common.sh
gpu_setup
BENCH_SHOW='ssr|back_depth' BENCH_LINES=9
SSR="--effects ssr --set post.ssr.max_distance=30"
# shellcheck disable=SC2086
{
bench ssr_linear $SSR --set post.ssr.variant=linear --set post.ssr.max_steps=600
bench ssr_dda $SSR --set post.ssr.variant=dda
bench ssr_hiz $SSR --set post.ssr.variant=hiz
bench ssr_hiz_no_back_faces $SSR --set post.ssr.variant=hiz --set post.ssr.back_faces=false
bench ssr_hiz_128 $SSR --set post.ssr.variant=hiz --set post.ssr.max_steps=128
bench ssr_linear_sharp $SSR --set post.ssr.variant=linear --set post.ssr.max_steps=600 --set post.ssr.glossy=false
bench ssr_hiz_sharp $SSR --set post.ssr.variant=hiz --set post.ssr.glossy=false
bench ssr_hiz_stochastic $SSR --set post.ssr.variant=hiz --set post.ssr.glossy_method=stochastic
bench ssr_hiz_stochastic_32 $SSR --set post.ssr.variant=hiz --set post.ssr.glossy_method=stochastic --set post.ssr.resolve_rays=32
bench ssr_linear_64 $SSR --set post.ssr.variant=linear
bench default
bench default_dda --set post.ssr.variant=dda
bench default_taa --set render.aa=none --set post.aa=taa
}
