#pragma once
// The visibility-buffer geometry paths (Burns & Hunt 2013, "The Visibility Buffer: A Cache-Friendly
// Approach to Deferred Shading"): geometry writes only depth and a triangle id per pixel
// (shaders/render/visibility_data.hlsli says how the id is made); a compute pass per material
// then rebuilds each pixel's surface from its triangle (barycentrics and their screen derivatives
// analytically, so texture mips stay right) and writes the G-buffer lighting reads. The id and
// depth come from the hardware rasterizer (render.geometry = visibility, this file) or from the
// compute rasterizer (compute, render/compute_raster.h).
#include "render/scene_passes.h"

namespace afterglow::render {

struct VisibilityImages {
    graph::ResourceId id = -1;     // R32_UINT, kVisibilityIdFormat
    graph::ResourceId depth = -1;  // reversed Z: D32 (raster) or R32F (compute)
};
inline constexpr VkFormat kVisibilityIdFormat = VK_FORMAT_R32_UINT;
// The resolve's albedo: display-encoded values in UNORM (sRGB formats cannot be storage images).
inline constexpr VkFormat kAlbedoEncodedFormat = VK_FORMAT_R8G8B8A8_UNORM;

// The path render.geometry names; throws (one line naming the setting and what is missing) when
// the device or the other settings cannot take it. `auto` becomes `automatic` (the measured
// choice, render/geometry_choice.h), or gbuffer where these settings need what that path lacks.
Geometry geometryPath(const gpu::Context& ctx, const RenderSettings& rs, Geometry automatic = Geometry::gbuffer);
// The passes that make the G-buffer by that path.
GBuffer addSurfacePasses(ScenePassContext& sp, const FrameShape& f, Geometry path);
// The shadow map by that path (the compute path rasterizes it in compute too).
graph::ResourceId addShadowPass(ScenePassContext& sp, uint32_t mapSize, Geometry path);
// SSR's back-face depth by that path.
graph::ResourceId addBackDepthPass(ScenePassContext& sp, const FrameShape& f, Geometry path);
// The planar reflection's mirrored G-buffer (`mirror`'s view): the compute path's rasterizer and
// resolve for compute, the G-buffer raster otherwise.
GBuffer addMirrorSurfacePasses(ScenePassContext& mirror, const FrameShape& f, Geometry path);

// The hardware raster of depth and ids at the render size.
VisibilityImages addVisibilityPass(ScenePassContext& sp, const FrameShape& f);
// The G-buffer from the ids: one dispatch per material the scene uses. Its depth is vis.depth.
GBuffer addVisibilityResolvePass(ScenePassContext& sp, const FrameShape& f, const VisibilityImages& vis);

}  // namespace afterglow::render
