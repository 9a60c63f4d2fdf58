#pragma once
// render.geometry = auto: the geometry path measured fastest on this device and driver
// (docs/geometry.md, "Which path auto picks"). Measured once, on first use, by rendering the
// built-in demo with each path the device can run; the result is kept in the user's cache
// (userCacheDir("geometry"), one file per device and driver) and logged, so later runs read it.
#include <filesystem>
#include <string>

#include "asset/scene.h"
#include "gpu/context.h"
#include "gpu/shader.h"

namespace afterglow::render {

// Median GPU time of a frame (ms) per path; negative where the path was not measured (the
// device cannot run it).
struct GeometryTimings {
    double gbuffer = -1, visibility = -1, compute = -1;
};
// The fastest measured path; gbuffer (the reference) when nothing else was measured or on a tie.
Geometry fastestGeometry(const GeometryTimings& t);

// The measurement: the demo at the size the frame goals are set at, each path warmed up, then
// `frames` rounds of one frame per path (on an H100 about a second in all, once per device).
struct GeometryMeasure {
    uint32_t width = 1920, height = 1080;
    int warmup = 10, frames = 15;
};
// The demo's frame by each path the device supports, with MSAA (the demo's 4×) or without.
GeometryTimings measureGeometryPaths(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const GeometryMeasure& m = {});

// auto's path: gbuffer on CPU devices (lavapipe: the resolve's per-pixel triangle work is what a
// CPU is slow at, measured in docs/geometry.md, and measuring would cost seconds); elsewhere
// cachedGeometry with this device's cache entry.
Geometry automaticGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa);
// The fastest path as `file` records it for this MSAA state; else measured by `m`, written there
// (with the other state's entry kept) and logged. An unreadable file is measured again, with a warning.
Geometry cachedGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const std::filesystem::path& file, const GeometryMeasure& m);

// The cache entry for `device`: userCacheDir("geometry") / a name from its name, driver and API version.
std::filesystem::path geometryCacheFile(const gpu::DeviceInfo& device);

}  // namespace afterglow::render
