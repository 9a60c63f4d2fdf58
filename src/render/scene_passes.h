#pragma once
// The scene passes, one function each, as the post effects are: shadow map, G-buffer, lighting
// and the SSAA resolve. Each declares what it reads and writes in the graph and returns the
// images it made; Renderer::buildGraph is the list of calls.
#include <vector>

#include "asset/scene.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "graph/graph.h"
#include "render/scene_gpu.h"

namespace afterglow::render {

struct ScenePassContext {
    gpu::Context& ctx;
    gpu::PipelineCache& pipelines;
    gpu::Samplers& samplers;
    graph::RenderGraph& graph;
    SceneGpu& gpu;
    const Scene& scene;
    // The view the G-buffer and lighting passes draw (the camera's unless set) and what their
    // passes' and images' names begin with ("planar." for the mirrored view).
    const ViewBuffers* view = nullptr;
    std::string prefix;
    const ViewBuffers& buffers() const { return view ? *view : gpu.camera; }
    std::string name(const char* n) const { return prefix + n; }
};

// The sizes and sample count of this frame's scene passes.
struct FrameShape {
    uint32_t width = 0, height = 0;              // the lit image: the output, or its resolution_scale fraction
    uint32_t k = 1;                              // SSAA factor (1 without SSAA)
    uint32_t renderWidth = 0, renderHeight = 0;  // width·k × height·k
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    bool msaa() const { return samples != VK_SAMPLE_COUNT_1_BIT; }
    bool ssaa() const { return k > 1; }
};
// Checks the anti-aliasing settings against the device and the size limits; throws naming the
// setting that cannot be met.
FrameShape frameShape(const gpu::Context& ctx, const RenderSettings& rs, uint32_t width, uint32_t height);

struct GBuffer {
    graph::ResourceId albedo = -1, normal = -1, material = -1, emissive = -1, depth = -1;
    graph::ResourceId velocity = -1;  // 0 where nothing was drawn
    // albedo holds display-encoded (sRGB) values in a UNORM image that lighting decodes (the
    // visibility resolve writes storage images, which sRGB formats cannot be).
    bool albedoEncoded = false;
};

// The lit image and the surface it shows, single-sample at the output size once resolved: what
// the post chain reads. Its velocity is complete (the sky's motion included).
struct LitFrame {
    graph::ResourceId hdr = -1, depth = -1, normal = -1, material = -1, velocity = -1;
    graph::ResourceId specular = -1;  // the environment specular's weight (lighting.hlsl's outSpecular)
};

// The shadow-casting light's depth map, or the 1×1 "everything lit" stand-in without one.
graph::ResourceId addShadowPass(ScenePassContext& sp, uint32_t mapSize);
GBuffer addGBufferPass(ScenePassContext& sp, const FrameShape& f);
// The closest back face's reversed-Z depth, single-sample at the lit image's size (FrameInputs::
// backDepth): front faces culled; double-sided and alpha-masked materials left out (0 there).
// The graph culls it unless an effect reads it (SSR's trace).
graph::ResourceId addBackDepthPass(ScenePassContext& sp, const FrameShape& f);
// With MSAA also resolves depth, normal and material to single-sample images for the post chain.
// `ambient`: the visibility of ambient and image-based light (RG, post::addSceneInputs), at the
// G-buffer's size or a 1×1 image of 1.
LitFrame addLightingPass(ScenePassContext& sp, const FrameShape& f, const GBuffer& g, graph::ResourceId shadow, graph::ResourceId ambient);
// Filters the k×-size lit image and surface down to the output size.
LitFrame addSsaaResolvePass(ScenePassContext& sp, const FrameShape& f, const GBuffer& g, const LitFrame& hires);

// View v's frame and instance buffers, the material buffer and material `m`'s six textures with
// their samplers (1×1 stand-ins for those it lacks), at bindings 0..14 as render/surface.hlsli
// declares them: the G-buffer pass's draws and the visibility resolve's dispatches.
gpu::Descriptors materialBindings(gpu::Descriptors d, const ViewBuffers& v, const SceneGpu& sg, const Material& m,
                                  VkSampler fallbackSampler);

// The G-buffer's five targets (all but depth) at the render size and sample count, first used as
// `firstUse`: the raster pass's colour attachments, or the visibility resolve's storage images
// (whose albedo, `albedoFormat`, is then UNORM: see GBuffer::albedoEncoded). Their names begin
// with `prefix`.
void createGBufferTargets(graph::PassBuilder& b, const FrameShape& f, VkFormat albedoFormat, graph::Usage firstUse, GBuffer& g,
                          const std::string& prefix = "");

// Dynamic rendering into `colors` and `depth` (each cleared to 0; depth may be VK_NULL_HANDLE),
// with the viewport and scissor over w×h. End with vkCmdEndRendering.
void beginRendering(VkCommandBuffer cmd, const std::vector<VkImageView>& colors, VkImageView depth, uint32_t w, uint32_t h);

}  // namespace afterglow::render
