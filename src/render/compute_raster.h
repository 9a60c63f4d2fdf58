#pragma once
// The compute rasterizer (render.geometry = compute): the visibility buffer's depth and triangle
// ids (render/visibility.h) made by compute shaders instead of the fixed-function rasterizer,
// and the shadow map through the same kernels. shaders/render/compute_raster.glsl says how it
// rasterizes; this file owns its buffers and records its dispatches as one graph pass each.
#include <string>
#include <vector>

#include "render/visibility.h"

namespace afterglow::render {

// What a device with (or without) these features lacks for the compute rasterizer: "" when
// nothing, else the Vulkan feature's name.
std::string computeRasterMissing(bool shaderInt64, bool bufferInt64Atomics);
// Whether `ctx` can run it; else `missing` (when given) names the feature it lacks.
bool computeRasterSupported(const gpu::Context& ctx, std::string* missing);
// Whether the device's own depth pass interpolates depth through the vertices' snapped
// (8 sub-pixel bit) window positions rather than the exact ones; the compute rasterizer follows.
bool depthFromSnappedVertices(const gpu::DeviceInfo& device);

// The visibility buffer's ids are 32-bit (shaders/render/visibility_data.hlsli): throws a
// one-line Error naming render.geometry when the scene draws 2^32 - 1 triangles or more. For
// both the visibility and the compute paths.
void checkTriangleIdBudget(uint64_t drawnTriangles);

// Depth (R32F, reversed Z) and ids (R32_UINT) at the render size, as addVisibilityPass gives
// them, of sp's view: the camera's, or the planar reflection's mirrored view (its clip plane
// clipped against, as the G-buffer pass's clip distance does). Throws a one-line Error for render.aa = msaa (no multisampled compute
// raster), for a device without 64-bit atomics and for a scene over the id budget. SSAA needs nothing special.
VisibilityImages addComputeRasterPass(ScenePassContext& sp, const FrameShape& f);
// The shadow map (D32, as addShadowPass's) through the same rasterizer; the 1×1 stand-in
// without a shadow-casting light.
graph::ResourceId addComputeShadowPass(ScenePassContext& sp, uint32_t mapSize);
// SSR's back-face depth (D32 at the lit image's size, as addBackDepthPass's): the camera's back
// faces, double-sided and alpha-masked materials left out.
graph::ResourceId addComputeBackDepthPass(ScenePassContext& sp, const FrameShape& f);

// What the last completed frame's pass queued (after a submit has finished): large triangles,
// (tile, triangle) pairs, and those that found the queue or the list full and were rasterized
// by one thread instead. For tests and benchmarks; waits for the device.
struct ComputeRasterCounters {
    uint32_t large = 0, pairs = 0, largeOverflow = 0, pairOverflow = 0;
};
ComputeRasterCounters readComputeRasterCounters(gpu::Context& ctx, const SceneGpu& g, bool shadow);
// The camera's words as its last completed frame left them: per pixel, each of its samples'
// (depth bits << 32 | ~id), 0 where nothing was drawn. For tests of per-sample coverage; waits
// for the device.
std::vector<uint64_t> readComputeRasterWords(gpu::Context& ctx, const SceneGpu& g);

}  // namespace afterglow::render
