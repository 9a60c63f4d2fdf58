#include "render/visibility.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "render/compute_raster.h"
#include "render/visibility_data.hlsli"

namespace afterglow::render {

using graph::PassKind;
using graph::ResourceId;
using graph::Usage;

Geometry geometryPath(const gpu::Context& ctx, const RenderSettings& rs, Geometry automatic) {
    Geometry g = rs.geometry;
    if (g == Geometry::automatic) {
        // auto: the measured choice (render/geometry_choice.h), or the reference where these
        // settings need something that path lacks.
        if (automatic == Geometry::automatic || automatic == Geometry::gbuffer) return Geometry::gbuffer;
        RenderSettings chosen = rs;
        chosen.geometry = automatic;
        try {
            return geometryPath(ctx, chosen);
        } catch (const Error&) { return Geometry::gbuffer; }
    }
    std::string missing;
    if (g == Geometry::compute && !computeRasterSupported(ctx, &missing))
        throw Error("render.geometry", fmt::format("compute needs {}, which {} lacks", missing, ctx.info().name));
    VkPhysicalDeviceFeatures has{};
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice(), &has);
    if (g != Geometry::gbuffer && rs.msaa() && !has.shaderStorageImageMultisample)
        throw Error("render.geometry",
                    fmt::format("{} with MSAA needs shaderStorageImageMultisample, which {} lacks", nameOf(g), ctx.info().name));
    if (g == Geometry::visibility && !ctx.geometryShader())
        throw Error("render.geometry",
                    fmt::format("visibility needs geometryShader (a fragment shader's primitive id), which {} lacks", ctx.info().name));
    return g;
}

GBuffer addSurfacePasses(ScenePassContext& sp, const FrameShape& f, Geometry path) {
    if (path == Geometry::gbuffer) return addGBufferPass(sp, f);
    VisibilityImages vis = path == Geometry::compute ? addComputeRasterPass(sp, f) : addVisibilityPass(sp, f);
    return addVisibilityResolvePass(sp, f, vis);
}

ResourceId addShadowPass(ScenePassContext& sp, uint32_t mapSize, Geometry path) {
    return path == Geometry::compute ? addComputeShadowPass(sp, mapSize) : addShadowPass(sp, mapSize);
}

ResourceId addBackDepthPass(ScenePassContext& sp, const FrameShape& f, Geometry path) {
    return path == Geometry::compute ? addComputeBackDepthPass(sp, f) : addBackDepthPass(sp, f);
}

GBuffer addMirrorSurfacePasses(ScenePassContext& mirror, const FrameShape& f, Geometry path) {
    // The hardware visibility pass has no clip distance: its mirrored view stays the G-buffer raster.
    return path == Geometry::compute ? addSurfacePasses(mirror, f, path) : addGBufferPass(mirror, f);
}

// The raster pipelines: one-sided (back faces culled) or two-sided, opaque (position only) or
// alpha-masked (the base colour's alpha decides).
static const gpu::Pipeline& visibilityPipeline(gpu::PipelineCache& pipelines, VkSampleCountFlagBits samples, bool twoSided, bool masked) {
    gpu::Pipeline::GraphicsDesc d;
    d.vertex = {"render/visibility.hlsl", masked ? "vsMasked" : "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}};
    d.fragment = {"render/visibility.hlsl", masked ? "psMasked" : "psMain", VK_SHADER_STAGE_FRAGMENT_BIT, {}};
    d.colorFormats = {kVisibilityIdFormat};
    d.depthFormat = kDepthFormat;
    d.samples = samples;
    d.cull = twoSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
    d.positionOnly = true;
    d.dynamicFrontFace = true;
    d.pushBytes = sizeof(shader::VisibilityPush);
    return pipelines.graphics(fmt::format("visibility:{}:{}:{}", int(samples), int(twoSided), int(masked)), d);
}

// One instance's draw: its pipeline, its base colour (masked materials), winding and first triangle.
static void drawVisibility(VkCommandBuffer cmd, gpu::Context& ctx, gpu::PipelineCache& pipelines, const SceneGpu& sg, const Scene& scene,
                           size_t i, VkSampleCountFlagBits samples, VkSampler fallbackSampler, uint32_t firstTriangle) {
    const Instance& inst = scene.instances[i];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    const Material& m = scene.materials[size_t(mesh.material)];
    const gpu::Pipeline& pipe = visibilityPipeline(pipelines, samples, m.doubleSided, m.alphaMask);
    gpu::bindPipeline(cmd, pipe);
    int t = m.baseColorTex;
    gpu::Descriptors()
        .buffer(0, sg.camera.instances.handle())
        .buffer(1, sg.materials.handle())
        .sampled(2, t >= 0 ? sg.textures[size_t(t)].view() : sg.white.view())
        .sampler(3, t >= 0 ? sg.textureSamplers[size_t(t)] : fallbackSampler)
        .buffer(4, sg.vertices.handle())
        .push(ctx, cmd, pipe);
    bool mirrored = glm::determinant(glm::mat3(inst.transform)) < 0.0f;
    vkCmdSetFrontFace(cmd, mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    gpu::pushConstants(cmd, pipe, shader::VisibilityPush{uint32_t(i), uint32_t(mesh.material), firstTriangle, 0});
    const auto& r = sg.meshes[size_t(inst.mesh)];
    vkCmdDrawIndexed(cmd, r.indexCount, 1, r.firstIndex, r.vertexOffset, 0);
}

VisibilityImages addVisibilityPass(ScenePassContext& sp, const FrameShape& f) {
    checkTriangleIdBudget(sp.gpu.drawnTriangles);
    // Built here, not while recording: the cache may compile.
    for (int twoSided = 0; twoSided < 2; ++twoSided)
        for (int masked = 0; masked < 2; ++masked) visibilityPipeline(sp.pipelines, f.samples, twoSided, masked);
    VkSampler matSampler = sp.samplers.linearRepeat.handle();
    gpu::Context* ctx = &sp.ctx;
    gpu::PipelineCache* pipelines = &sp.pipelines;
    const SceneGpu* sg = &sp.gpu;
    const Scene* scene = &sp.scene;
    const uint32_t rw = f.renderWidth, rh = f.renderHeight;
    const VkSampleCountFlagBits samples = f.samples;
    VisibilityImages v;
    sp.graph
        .addPass("visibility", PassKind::Graphics,
                 [&](graph::PassBuilder& b) {
                     v.id = b.create("visibility.id", rw, rh, kVisibilityIdFormat, Usage::ColorAttachment, 1, samples);
                     v.depth = b.create("gbuffer.depth", rw, rh, kDepthFormat, Usage::DepthAttachment, 1, samples);
                 })
        .execute([=](graph::PassContext& p) {
            beginRendering(p.cmd, {p.image(v.id).view()}, p.image(v.depth).view(), rw, rh);
            VkDeviceSize off = 0;
            VkBuffer vb = sg->vertices.handle();
            vkCmdBindVertexBuffers(p.cmd, 0, 1, &vb, &off);
            vkCmdBindIndexBuffer(p.cmd, sg->indices.handle(), 0, VK_INDEX_TYPE_UINT32);
            uint32_t first = 0;
            for (size_t i = 0; i < scene->instances.size(); ++i) {
                if (instanceInView(sg->camera, *sg, *scene, i))
                    drawVisibility(p.cmd, *ctx, *pipelines, *sg, *scene, i, samples, matSampler, first);
                first += sg->meshes[size_t(scene->instances[i].mesh)].indexCount / 3;
            }
            vkCmdEndRendering(p.cmd);
        });
    return v;
}

// The texture sets the instances use, each once, in order of first use, with the first material
// of each (whose textures the set's dispatch binds).
struct ResolveSet {
    uint32_t set, material;
};
static std::vector<ResolveSet> usedTextureSets(const Scene& scene) {
    const std::vector<uint32_t> sets = textureSets(scene);
    std::vector<ResolveSet> out;
    for (const Instance& in : scene.instances) {
        uint32_t m = uint32_t(scene.meshes[size_t(in.mesh)].material);
        if (std::none_of(out.begin(), out.end(), [&](const ResolveSet& r) { return r.set == sets[m]; })) out.push_back({sets[m], m});
    }
    return out;
}

// The resolve's images, in the order of its bindings 18..24: ids, the five G-buffer targets
// and the tile classes.
using ResolveImages = std::array<VkImageView, 7>;

// One dispatch of `pipe` (the classification, or texture set `r`'s resolve) over the image, with
// the set's textures bound, for view `v`.
static void dispatchResolve(VkCommandBuffer cmd, gpu::Context& ctx, const gpu::Pipeline& pipe, const ViewBuffers& v, const SceneGpu& sg,
                            const Scene& scene, const ResolveImages& images, ResolveSet r, bool writeEmpty, VkSampler fallbackSampler,
                            uint32_t w, uint32_t h) {
    static const Material none{};  // a scene without materials draws nothing; its dispatch clears
    const Material& m = r.material < scene.materials.size() ? scene.materials[r.material] : none;
    gpu::bindPipeline(cmd, pipe);
    materialBindings(gpu::Descriptors(), v, sg, m, fallbackSampler)
        .buffer(15, sg.draws.handle())
        .buffer(16, sg.vertices.handle())
        .buffer(17, sg.indices.handle())
        .sampled(18, images[0])
        .storage(19, images[1])
        .storage(20, images[2])
        .storage(21, images[3])
        .storage(22, images[4])
        .storage(23, images[5])
        .storage(24, images[6])
        .push(ctx, cmd, pipe);
    gpu::pushConstants(cmd, pipe, shader::VisibilityResolvePush{r.set, uint32_t(scene.instances.size()), writeEmpty ? 1u : 0u, 0});
    gpu::dispatch2D(cmd, w, h);
}

static const gpu::Pipeline& resolvePipeline(gpu::PipelineCache& pipelines, VkSampleCountFlagBits samples, bool classify) {
    return pipelines.compute({"render/visibility_resolve.glsl",
                              "main",
                              VK_SHADER_STAGE_COMPUTE_BIT,
                              {{"MSAA_SAMPLES", std::to_string(int(samples))}, {"CLASSIFY", classify ? "1" : "0"}}},
                             sizeof(shader::VisibilityResolvePush));
}

// The G-buffer targets at the render size (multisampled with MSAA) and the 8×8 tiles' classes.
static ResourceId createResolveTargets(graph::PassBuilder& b, const ScenePassContext& sp, const FrameShape& f, GBuffer& g) {
    createGBufferTargets(b, f, kAlbedoEncodedFormat, Usage::StorageWrite, g, sp.prefix);
    return b.create(sp.name("visibility.tiles"), (f.renderWidth + 7) / 8, (f.renderHeight + 7) / 8, VK_FORMAT_R32G32B32A32_UINT,
                    Usage::StorageWrite);
}

GBuffer addVisibilityResolvePass(ScenePassContext& sp, const FrameShape& f, const VisibilityImages& vis) {
    const gpu::Pipeline& classify = resolvePipeline(sp.pipelines, f.samples, true);
    const gpu::Pipeline& resolve = resolvePipeline(sp.pipelines, f.samples, false);
    VkSampler matSampler = sp.samplers.linearRepeat.handle();
    gpu::Context* ctx = &sp.ctx;
    const SceneGpu* sg = &sp.gpu;
    const ViewBuffers* view = &sp.buffers();
    const Scene* scene = &sp.scene;
    std::vector<ResolveSet> sets = usedTextureSets(sp.scene);
    if (sets.empty()) sets.push_back({0, 0});  // still one dispatch: it clears
    const uint32_t rw = f.renderWidth, rh = f.renderHeight;
    GBuffer g;
    g.depth = vis.depth;
    g.albedoEncoded = true;
    const ResourceId id = vis.id;
    ResourceId tiles = -1;
    sp.graph
        .addPass(sp.name("visibility.resolve"), PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(id);
                     tiles = createResolveTargets(b, sp, f, g);
                 })
        .execute([=, &classify, &resolve](graph::PassContext& p) {
            ResolveImages images{p.image(id).view(),         p.image(g.albedo).view(),   p.image(g.normal).view(),
                                 p.image(g.material).view(), p.image(g.emissive).view(), p.image(g.velocity).view(),
                                 p.image(tiles).view()};
            dispatchResolve(p.cmd, *ctx, classify, *view, *sg, *scene, images, sets[0], false, matSampler, rw, rh);
            gpu::memoryBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
            // Each sample is written by one dispatch only (its texture set's, or the first for
            // empty ones): no barrier between them.
            for (size_t k = 0; k < sets.size(); ++k)
                dispatchResolve(p.cmd, *ctx, resolve, *view, *sg, *scene, images, sets[k], k == 0, matSampler, rw, rh);
        });
    return g;
}

}  // namespace afterglow::render
