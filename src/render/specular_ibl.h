#pragma once
// Image-based specular light as the split sum (Karis 2013, "Real Shading in Unreal Engine 4"):
// the environment prefiltered with GGX for one roughness per mip, and the DFG table, the GGX
// directional albedo written as f0·A + B per (n·v, roughness). render.ibl_specular = box keeps the
// earlier box-filtered chain and the analytic fit of the DFG term instead.
#include <glm/glm.hpp>
#include <vector>

#include "asset/scene.h"
#include "gpu/shader.h"
#include "render/scene_gpu.h"

namespace afterglow::render {

// The size of the DFG table, per side: n·v along x, roughness along y, at texel centres.
constexpr uint32_t kDfgSize = 64;

// (A, B) of the DFG table at n·v = (i + ½)/size, roughness = (j + ½)/size, row j: for GGX with
// the height-correlated Smith visibility that lighting uses (common/brdf.hlsli), by importance
// sampling the GGX normals with `samples` Hammersley points.
std::vector<glm::vec2> computeDfg(uint32_t size, uint32_t samples);
// One entry: the same integral at one (n·v, roughness).
glm::vec2 dfgAt(float NoV, float roughness, uint32_t samples);

// The map of `box` (READ_ONLY_OPTIMAL, its box-filtered mips) prefiltered with GGX: mip m for
// roughness m / (mips - 1), mip 0 the map itself; `samples` GGX samples per texel.
gpu::Image prefilterEnvironment(gpu::Context& ctx, gpu::ShaderCompiler& sc, const gpu::Image& box, uint32_t samples);

// Makes g.envSpecular and g.dfg as the scene's render.ibl_specular says.
void prepareSpecularIbl(gpu::Context& ctx, gpu::ShaderCompiler& sc, const Scene& scene, SceneGpu& g);

}  // namespace afterglow::render
