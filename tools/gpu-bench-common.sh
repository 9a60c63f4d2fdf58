# Sourced by the tools/gpu-*.sh scripts on the NVIDIA machine (shared/GPU.md): the set-up every
# run needs and the one `bench` helper they share, so that each script says only what it measures.
# Carry `.gl` and `.gpu.tar.xz` (tools/gpu-bundle.sh).

# The driver from .gl, the bundle's executables, libraries, layer and the Debian assets the demo
# reads, at the paths they were built with.
gpu_setup() {
  AG=.gpu/bin/afterglow
  # A script run by another (gpu-geometry.sh runs gpu-reflections.sh) finds it done.
  [ -n "${AFTERGLOW_GPU_READY:-}" ] && [ -x "$AG" ] && return 0
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
  tar -xJf .gpu.tar.xz && cp -r .gpu/assets/usr /
  export LD_LIBRARY_PATH=$PWD/.gpu/lib VK_LAYER_PATH=$PWD/.gpu/layer AFTERGLOW_GPU_READY=1
}

# The GPU tests find the executable and the tree where they were built.
gpu_link_build() {
  mkdir -p /work build/release && ln -sfn "$PWD" /work/main && ln -sf ../../.gpu/bin/afterglow build/release/afterglow
}

# What `bench` runs and prints: the scene and its bench arguments, the pass lines worth showing
# (an extended regex) and how many, the folder its reports land in, and a time limit per bench.
BENCH_ARGS="demo --resolutions ${RESOLUTION:-1920x1080} --frames ${FRAMES:-200} --warmup 20 --no-variants --no-scaling"
BENCH_SHOW='^$'
BENCH_LINES=12
BENCH_DIR=${OUT:-/tmp}
BENCH_TIMEOUT=300

# bench NAME [ARGS...]: `afterglow bench $BENCH_ARGS ARGS` into $BENCH_DIR/bench_NAME.{json,txt};
# prints its frame time and the passes BENCH_SHOW picks.
bench() {
  local name=$1; shift
  local txt="$BENCH_DIR/bench_$name.txt"
  # shellcheck disable=SC2086
  timeout "$BENCH_TIMEOUT" "$AG" bench $BENCH_ARGS "$@" -o "$BENCH_DIR/bench_$name.json" > "$txt" 2>&1
  echo "$name rc $?: $(grep -E 'frame GPU' "$txt" | head -1)"
  grep -E "$BENCH_SHOW" "$txt" | head -"$BENCH_LINES"
}
