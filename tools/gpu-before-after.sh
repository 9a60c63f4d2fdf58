#!/usr/bin/env bash
# On the NVIDIA machine (shared/GPU.md): the GPU test suite of this build, then `afterglow bench`
# of an earlier build and of this one, interleaved ROUNDS times, all in one run so that both
# see the same card and clocks. Carry `.gl`, `.gpu.tar.xz` (tools/gpu-bundle.sh) and
# `.gpu-before.tar.xz` (.gpu-before/bin/afterglow, the earlier commit's stripped executable, and
# .gpu-before/shaders, its tree's shaders; it uses this bundle's libraries). Reports land in $OUT.
set -uo pipefail
source tools/gpu-bench-common.sh
gpu_setup
gpu_link_build
tar -xJf .gpu-before.tar.xz
ARGS="demo --resolutions ${RESOLUTIONS:-1280x720,1920x1080} --frames ${FRAMES:-200} --warmup 20 --no-scaling"
LD_LIBRARY_PATH=$PWD/.gpu/lib timeout 240 .gpu/bin/afterglow_tests --gtest_brief=1 > "$OUT/tests.txt" 2>&1
echo "tests rc $?: $(tail -3 "$OUT/tests.txt" | tr '\n' ' ')"
for i in $(seq 1 "${ROUNDS:-2}"); do
  AFTERGLOW_SHADERS=$PWD/.gpu-before/shaders LD_LIBRARY_PATH=$PWD/.gpu/lib \
    .gpu-before/bin/afterglow bench $ARGS -o "$OUT/before_$i.json" | grep -E "post|frame" | head -4
  LD_LIBRARY_PATH=$PWD/.gpu/lib .gpu/bin/afterglow bench $ARGS -o "$OUT/after_$i.json" | grep -E "post|frame" | head -4
done
