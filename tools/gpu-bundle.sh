#!/usr/bin/env bash
# Packs a Release build for the NVIDIA machine (shared/GPU.md): the executables, the shared
# libraries they need that the machine lacks, the Khronos validation layer, and the Debian assets
# the built-in demo and the GPU tests read. Output: .gpu/ (ignored by git), carried with `.gl`.
# With --bench-only, no test executable and no layer; with --fuzz, also the fuzz targets (build/fuzz, unstripped for their reports) and their
# corpora, for long fuzzing runs on the machine's 16 cores.
# There, after GPU.md's set-up: `tar -xJf .gpu.tar.xz && cp -r .gpu/assets/usr / &&
# mkdir -p build/release && ln -sf ../../.gpu/bin/afterglow build/release/afterglow`, a link
# /work/main to the tree, LD_LIBRARY_PATH=.gpu/lib VK_LAYER_PATH=.gpu/layer; the tests then find
# the executable and every file they read at the paths they were built with.
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf .gpu && mkdir -p .gpu/bin .gpu/lib .gpu/layer .gpu/assets
cp build/release/afterglow build/release/afterglow_tests .gpu/bin/
# The shared libraries the executables $@ need, from Debian's -dev packages; glibc, libstdc++ and
# the Vulkan loader come from the machine / .gl.
copy_libs() {
  ldd "$@" | awk '/=> \//{print $3}' | sort -u |
    grep -vE '/(libc|libm|libstdc\+\+|libgcc_s|libvulkan|ld-linux)[.-]' | xargs -I{} cp -L {} .gpu/lib/
}
copy_libs build/release/afterglow build/release/afterglow_tests
cp /usr/lib/x86_64-linux-gnu/libVkLayer_khronos_validation.so .gpu/layer/
sed 's|"library_path": *"[^"]*"|"library_path": "./libVkLayer_khronos_validation.so"|' \
  /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json > .gpu/layer/VkLayer_khronos_validation.json
m=/usr/share/assimp/models
for f in $m/Collada/teapot_instancenodes.DAE $m/Collada/duck.dae $m/Collada/duckCM.tga $m/PLY/cube.ply \
         $m/OBJ/spider.obj $m/OBJ/spider.mtl $m/OBJ/SpiderTex.jpg $m/OBJ/drkwood2.jpg $m/OBJ/engineflare1.jpg \
         $m/OBJ/wal67ar_small.jpg $m/OBJ/wal69ar_small.jpg $m/glTF2/BoxTextured-glTF $m/glTF2/BoxTextured-glTF-Binary \
         $m/glTF2/2CylinderEngine-glTF-Binary $m/glTF2/ClearCoat-glTF \
         /usr/share/blender/datafiles/studiolights/world/sunset.exr; do
  mkdir -p ".gpu/assets$(dirname "$f")" && cp -r "$f" ".gpu/assets$(dirname "$f")/"
done
strip .gpu/bin/*
# --bench-only: the executable alone, no tests and no validation layer (a smaller carry, for
# benchmark runs when the tree itself is large).
if [ "${1:-}" = "--bench-only" ]; then
  rm -rf .gpu/layer .gpu/bin/afterglow_tests
  mkdir -p .gpu/layer
fi
if [ "${1:-}" = "--fuzz" ]; then
  mkdir -p .gpu/fuzz
  cp build/fuzz/fuzz_model build/fuzz/fuzz_image .gpu/fuzz/
  copy_libs build/fuzz/fuzz_model build/fuzz/fuzz_image
  cp -r fuzz/corpus .gpu/fuzz/seeds
  [ -d build/fuzz/corpus ] && cp -r build/fuzz/corpus .gpu/fuzz/grown
fi
# The machine takes 64 MiB per call: carry the bundle compressed.
tar -cf - .gpu | xz -9e -T2 > .gpu.tar.xz  # -9e: the carry is capped at 64 MiB with the tree
ls -la .gpu.tar.xz
