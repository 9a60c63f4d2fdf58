#include "render/scene_passes.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/limits.h"
#include "core/math.h"
#include "render/gbuffer_push.hlsli"
#include "render/shadow_push.hlsli"
#include "render/ssaa_resolve_push.hlsli"

namespace afterglow::render {

using graph::PassKind;
using graph::ResourceId;
using graph::Usage;

FrameShape frameShape(const gpu::Context& ctx, const RenderSettings& rs, uint32_t width, uint32_t height) {
    bool msaa = rs.msaa(), ssaa = rs.ssaa();
    if (msaa && rs.msaaSamples != 2 && rs.msaaSamples != 4 && rs.msaaSamples != 8)
        throw Error("render.msaa_samples", fmt::format("{} is not one of 2, 4, 8", rs.msaaSamples));
    FrameShape f;
    f.samples = msaa ? VkSampleCountFlagBits(rs.msaaSamples) : VK_SAMPLE_COUNT_1_BIT;
    if (msaa) {
        const VkPhysicalDeviceLimits& lim = ctx.properties().limits;
        VkSampleCountFlags supported =
            lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts & lim.sampledImageColorSampleCounts;
        if (!(supported & f.samples))
            throw Error("render.msaa_samples", fmt::format("{}× MSAA is not supported by {}", rs.msaaSamples, ctx.info().name));
    }
    f.k = ssaa ? uint32_t(rs.ssaaFactor) : 1u;
    f.width = width;
    f.height = height;
    f.renderWidth = width * f.k;
    f.renderHeight = height * f.k;
    if (f.renderWidth > uint32_t(limits().maxOutputSize) || f.renderHeight > uint32_t(limits().maxOutputSize))
        throw Error("render", fmt::format("render size {}x{} (with SSAA {}×) exceeds the limit of {}", f.renderWidth, f.renderHeight, f.k,
                                          limits().maxOutputSize));
    return f;
}

void beginRendering(VkCommandBuffer cmd, const std::vector<VkImageView>& colors, VkImageView depth, uint32_t w, uint32_t h) {
    std::vector<VkRenderingAttachmentInfo> ca(colors.size(), {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO});
    for (size_t i = 0; i < colors.size(); ++i) {
        ca[i].imageView = colors[i];
        ca[i].imageLayout = VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL;
        ca[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        ca[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        ca[i].clearValue.color = {{0, 0, 0, 0}};
    }
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = depth;
    da.imageLayout = VK_IMAGE_LAYOUT_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    da.clearValue.depthStencil = {0.0f, 0};  // reversed Z: 0 is far
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {w, h}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = uint32_t(ca.size());
    ri.pColorAttachments = ca.data();
    ri.pDepthAttachment = depth ? &da : nullptr;
    vkCmdBeginRendering(cmd, &ri);
    VkViewport vp{0, 0, float(w), float(h), 0, 1};
    VkRect2D sc{{0, 0}, {w, h}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

static void bindSceneGeometry(VkCommandBuffer cmd, const SceneGpu& g) {
    VkDeviceSize off = 0;
    VkBuffer vb = g.vertices.handle();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &off);
    vkCmdBindIndexBuffer(cmd, g.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
}

ResourceId addShadowPass(ScenePassContext& sp, uint32_t size) {
    SceneGpu& g = sp.gpu;
    if (!g.hasShadow) return sp.graph.import("shadow.none", g.noShadow, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    gpu::Pipeline::GraphicsDesc d;
    d.vertex = {"render/shadow.hlsl", "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}};
    d.depthFormat = kDepthFormat;
    d.cull = VK_CULL_MODE_NONE;
    d.positionOnly = true;
    d.pushBytes = sizeof(shader::ShadowPush);
    const gpu::Pipeline& pipe = sp.pipelines.graphics("shadow", d);
    glm::mat4 lightVP = shadowViewProj(g, sp.scene.lights[size_t(g.shadowLight)]);
    const SceneGpu* sg = &g;
    const Scene* scene = &sp.scene;
    ResourceId shadow = -1;
    sp.graph
        .addPass("shadow", PassKind::Graphics,
                 [&](graph::PassBuilder& b) { shadow = b.create("shadow.map", size, size, kDepthFormat, Usage::DepthAttachment); })
        .execute([=, &pipe](graph::PassContext& p) {
            beginRendering(p.cmd, {}, p.image(shadow).view(), size, size);
            gpu::bindPipeline(p.cmd, pipe);
            bindSceneGeometry(p.cmd, *sg);
            for (const Instance& inst : scene->instances) {
                glm::mat4 m = lightVP * inst.transform;
                gpu::pushConstants(p.cmd, pipe, shader::ShadowPush{m});
                const auto& r = sg->meshes[size_t(inst.mesh)];
                vkCmdDrawIndexed(p.cmd, r.indexCount, 1, r.firstIndex, r.vertexOffset, 0);
            }
            vkCmdEndRendering(p.cmd);
        });
    return shadow;
}

// The G-buffer pipelines: one-sided (back faces culled) and two-sided materials.
static std::array<const gpu::Pipeline*, 2> gbufferPipelines(gpu::PipelineCache& pipelines, VkSampleCountFlagBits samples) {
    std::array<const gpu::Pipeline*, 2> pipes{};
    for (int twoSided = 0; twoSided < 2; ++twoSided) {
        gpu::Pipeline::GraphicsDesc d;
        d.vertex = {"render/gbuffer.hlsl", "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}};
        d.fragment = {"render/gbuffer.hlsl", "psMain", VK_SHADER_STAGE_FRAGMENT_BIT, {}};
        d.colorFormats = {kAlbedoFormat, kNormalFormat, kMaterialFormat, kEmissiveFormat, kVelocityFormat};
        d.depthFormat = kDepthFormat;
        d.samples = samples;
        d.cull = twoSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
        d.dynamicFrontFace = true;
        d.pushBytes = sizeof(shader::GBufferPush);
        pipes[size_t(twoSided)] = &pipelines.graphics(fmt::format("gbuffer:{}:{}", int(samples), twoSided), d);
    }
    return pipes;
}

gpu::Descriptors materialBindings(gpu::Descriptors d, const ViewBuffers& v, const SceneGpu& sg, const Material& m,
                                  VkSampler fallbackSampler) {
    auto tex = [&](int t, const gpu::Image& fallback) { return t >= 0 ? sg.textures[size_t(t)].view() : fallback.view(); };
    auto smp = [&](int t) { return t >= 0 ? sg.textureSamplers[size_t(t)] : fallbackSampler; };
    d.uniform(0, v.frameUbo.handle())
        .buffer(1, v.instances.handle())
        .buffer(2, sg.materials.handle())
        .sampled(3, tex(m.baseColorTex, sg.white))
        .sampled(4, tex(m.normalTex, sg.flatNormal))
        .sampled(5, tex(m.metalRoughTex, sg.white))
        .sampled(6, tex(m.occlusionTex, sg.white))
        .sampled(7, tex(m.emissiveTex, sg.white))
        .sampled(8, tex(m.specularTex, sg.white))
        .sampler(9, smp(m.baseColorTex))
        .sampler(10, smp(m.normalTex))
        .sampler(11, smp(m.metalRoughTex))
        .sampler(12, smp(m.occlusionTex))
        .sampler(13, smp(m.emissiveTex))
        .sampler(14, smp(m.specularTex));
    return d;
}

void createGBufferTargets(graph::PassBuilder& b, const FrameShape& f, VkFormat albedoFormat, Usage firstUse, GBuffer& g,
                          const std::string& prefix) {
    const uint32_t rw = f.renderWidth, rh = f.renderHeight;
    g.albedo = b.create(prefix + "gbuffer.albedo", rw, rh, albedoFormat, firstUse, 1, f.samples);
    g.normal = b.create(prefix + "gbuffer.normal", rw, rh, kNormalFormat, firstUse, 1, f.samples);
    g.material = b.create(prefix + "gbuffer.material", rw, rh, kMaterialFormat, firstUse, 1, f.samples);
    g.emissive = b.create(prefix + "gbuffer.emissive", rw, rh, kEmissiveFormat, firstUse, 1, f.samples);
    g.velocity = b.create(prefix + "gbuffer.velocity", rw, rh, kVelocityFormat, firstUse, 1, f.samples);
    b.viewAs(g.velocity, graph::ViewAs::Velocity);
}

// Instance i's push constants, front face and draw: a mirroring transform (negative
// determinant) turns counter-clockwise triangles clockwise on screen, so the front face flips
// and culling keeps the outside (or, front faces culled, the inside).
static void drawFacing(VkCommandBuffer cmd, const SceneGpu& sg, const Scene& scene, size_t i, const gpu::Pipeline& pipe) {
    const Instance& inst = scene.instances[i];
    bool mirrored = glm::determinant(glm::mat3(inst.transform)) < 0.0f;
    vkCmdSetFrontFace(cmd, mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    gpu::pushConstants(cmd, pipe, shader::GBufferPush{uint32_t(i), uint32_t(scene.meshes[size_t(inst.mesh)].material)});
    const auto& r = sg.meshes[size_t(inst.mesh)];
    vkCmdDrawIndexed(cmd, r.indexCount, 1, r.firstIndex, r.vertexOffset, 0);
}

// One instance's material textures and samplers, its front face and its draw.
static void drawInstance(VkCommandBuffer cmd, gpu::Context& ctx, const ViewBuffers& v, const SceneGpu& sg, const Scene& scene, size_t i,
                         const gpu::Pipeline& pipe, VkSampler fallbackSampler) {
    const Instance& inst = scene.instances[i];
    const Mesh& mesh = scene.meshes[size_t(inst.mesh)];
    const Material& m = scene.materials[size_t(mesh.material)];
    materialBindings(gpu::Descriptors(), v, sg, m, fallbackSampler).push(ctx, cmd, pipe);
    drawFacing(cmd, sg, scene, i, pipe);
}

ResourceId addBackDepthPass(ScenePassContext& sp, const FrameShape& f) {
    gpu::Pipeline::GraphicsDesc d;
    d.vertex = {"render/back_depth.hlsl", "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}};
    d.depthFormat = kDepthFormat;
    d.cull = VK_CULL_MODE_FRONT_BIT;
    d.positionOnly = true;
    d.dynamicFrontFace = true;
    d.pushBytes = sizeof(shader::GBufferPush);
    const gpu::Pipeline& pipe = sp.pipelines.graphics("back_depth", d);
    gpu::Context* ctx = &sp.ctx;
    const SceneGpu* sg = &sp.gpu;
    const Scene* scene = &sp.scene;
    const uint32_t w = f.width, h = f.height;
    ResourceId depth = -1;
    sp.graph
        .addPass("back_depth", PassKind::Graphics,
                 [&](graph::PassBuilder& b) { depth = b.create("back_depth.depth", w, h, kDepthFormat, Usage::DepthAttachment); })
        .execute([=, &pipe](graph::PassContext& p) {
            beginRendering(p.cmd, {}, p.image(depth).view(), w, h);
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors().buffer(1, sg->camera.instances.handle()).push(*ctx, p.cmd, pipe);
            bindSceneGeometry(p.cmd, *sg);
            for (size_t i = 0; i < scene->instances.size(); ++i) {
                // Open and cut-out surfaces bound nothing: their pixels keep SSR's thickness, or
                // (a closed object's back faces lying behind them) the gap to those, at least a
                // third of it (ssr.hlsl's thicknessAt).
                const Material& m = scene->materials[size_t(scene->meshes[size_t(scene->instances[i].mesh)].material)];
                if (m.doubleSided || m.alphaMask || !instanceInView(sg->camera, *sg, *scene, i)) continue;
                drawFacing(p.cmd, *sg, *scene, i, pipe);
            }
            vkCmdEndRendering(p.cmd);
        });
    return depth;
}

GBuffer addGBufferPass(ScenePassContext& sp, const FrameShape& f) {
    std::array<const gpu::Pipeline*, 2> pipes = gbufferPipelines(sp.pipelines, f.samples);
    VkSampler matSampler = sp.samplers.linearRepeat.handle();  // for the 1×1 stand-ins of absent textures
    gpu::Context* ctx = &sp.ctx;
    const SceneGpu* sg = &sp.gpu;
    const ViewBuffers* view = &sp.buffers();
    const Scene* scene = &sp.scene;
    const uint32_t rw = f.renderWidth, rh = f.renderHeight;
    GBuffer g;
    sp.graph
        .addPass(sp.name("gbuffer"), PassKind::Graphics,
                 [&](graph::PassBuilder& b) {
                     createGBufferTargets(b, f, kAlbedoFormat, Usage::ColorAttachment, g, sp.prefix);
                     g.depth = b.create(sp.name("gbuffer.depth"), rw, rh, kDepthFormat, Usage::DepthAttachment, 1, f.samples);
                 })
        .execute([=](graph::PassContext& p) {
            beginRendering(p.cmd,
                           {p.image(g.albedo).view(), p.image(g.normal).view(), p.image(g.material).view(), p.image(g.emissive).view(),
                            p.image(g.velocity).view()},
                           p.image(g.depth).view(), rw, rh);
            bindSceneGeometry(p.cmd, *sg);
            const gpu::Pipeline* bound = nullptr;
            for (size_t i = 0; i < scene->instances.size(); ++i) {
                if (!instanceInView(*view, *sg, *scene, i)) continue;
                const Mesh& mesh = scene->meshes[size_t(scene->instances[i].mesh)];
                const gpu::Pipeline* pipe = pipes[scene->materials[size_t(mesh.material)].doubleSided ? 1 : 0];
                if (pipe != bound) gpu::bindPipeline(p.cmd, *pipe), bound = pipe;
                drawInstance(p.cmd, *ctx, *view, *sg, *scene, i, *pipe, matSampler);
            }
            vkCmdEndRendering(p.cmd);
        });
    return g;
}

LitFrame addLightingPass(ScenePassContext& sp, const FrameShape& f, const GBuffer& g, ResourceId shadow, ResourceId ambient) {
    const bool msaa = f.msaa();
    const gpu::Pipeline& pipe =
        sp.pipelines.compute({"render/lighting.hlsl",
                              "main",
                              VK_SHADER_STAGE_COMPUTE_BIT,
                              {{"MSAA_SAMPLES", std::to_string(int(f.samples))}, {"ALBEDO_ENCODED", g.albedoEncoded ? "1" : "0"}}});
    LitFrame lit{-1, g.depth, g.normal, g.material, -1, -1};
    VkSampler shadowSampler = sp.samplers.shadowCompare.handle(), envSampler = sp.samplers.linearWrapU.handle(),
              pointSampler = sp.samplers.pointClamp.handle(), linearSampler = sp.samplers.linearClamp.handle();
    gpu::Context* ctx = &sp.ctx;
    const SceneGpu* sg = &sp.gpu;
    const ViewBuffers* view = &sp.buffers();
    const uint32_t w = f.width, h = f.height, rw = f.renderWidth, rh = f.renderHeight;
    sp.graph
        .addPass(sp.name("lighting"), PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (ResourceId r : {g.albedo, g.normal, g.material, g.emissive, g.depth, g.velocity, shadow, ambient}) b.read(r);
                     lit.hdr = b.create(sp.name(f.ssaa() ? "lighting.hdr_hires" : "lighting.hdr"), rw, rh, kHdrFormat, Usage::StorageWrite);
                     lit.velocity = b.create(sp.name("lighting.velocity"), rw, rh, kVelocityFormat, Usage::StorageWrite);
                     b.viewAs(lit.velocity, graph::ViewAs::Velocity);
                     lit.specular = b.create(sp.name(f.ssaa() ? "lighting.specular_hires" : "lighting.specular"), rw, rh, kHdrFormat,
                                             Usage::StorageWrite);
                     if (msaa) {
                         lit.depth = b.create("lighting.depth", w, h, VK_FORMAT_R32_SFLOAT, Usage::StorageWrite);
                         lit.normal = b.create("lighting.normal", w, h, kNormalFormat, Usage::StorageWrite);
                         lit.material = b.create("lighting.material", w, h, kMaterialFormat, Usage::StorageWrite);
                     }
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors d;
            d.uniform(0, view->frameUbo.handle())
                .buffer(1, view->lights.handle())
                .sampled(2, p.image(g.albedo).view())
                .sampled(3, p.image(g.normal).view())
                .sampled(4, p.image(g.material).view())
                .sampled(5, p.image(g.emissive).view())
                .sampled(6, p.image(g.depth).view())
                .sampled(7, p.image(shadow).view())
                .sampler(8, shadowSampler)
                .sampled(9, sg->specularView())
                .sampler(10, envSampler)
                .storage(11, p.image(lit.hdr).view())
                .sampled(15, p.image(g.velocity).view())
                .storage(16, p.image(lit.velocity).view())
                .sampled(17, p.image(ambient).view())
                .sampler(18, pointSampler)
                .sampled(19, sg->dfg.view())
                .sampler(20, linearSampler)
                .storage(21, p.image(lit.specular).view());
            if (msaa)
                d.storage(12, p.image(lit.depth).view()).storage(13, p.image(lit.normal).view()).storage(14, p.image(lit.material).view());
            d.push(*ctx, p.cmd, pipe);
            gpu::dispatch2D(p.cmd, rw, rh);
        });
    return lit;
}

LitFrame addSsaaResolvePass(ScenePassContext& sp, const FrameShape& f, const GBuffer& g, const LitFrame& hires) {
    using Push = shader::SsaaResolvePush;
    const gpu::Pipeline& pipe = sp.pipelines.compute({"render/ssaa_resolve.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    LitFrame out;
    gpu::Context* ctx = &sp.ctx;
    const uint32_t w = f.width, h = f.height, k = f.k;
    const ResourceId hiColor = hires.hdr, depth = g.depth, normal = g.normal, material = g.material, velocity = hires.velocity,
                     specular = hires.specular;
    sp.graph
        .addPass("ssaa.resolve", PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (ResourceId r : {hiColor, depth, normal, material, velocity, specular}) b.read(r);
                     out.hdr = b.create("ssaa.hdr", w, h, kHdrFormat, Usage::StorageWrite);
                     out.depth = b.create("ssaa.depth", w, h, VK_FORMAT_R32_SFLOAT, Usage::StorageWrite);
                     out.normal = b.create("ssaa.normal", w, h, kNormalFormat, Usage::StorageWrite);
                     out.material = b.create("ssaa.material", w, h, kMaterialFormat, Usage::StorageWrite);
                     out.velocity = b.create("ssaa.velocity", w, h, kVelocityFormat, Usage::StorageWrite);
                     b.viewAs(out.velocity, graph::ViewAs::Velocity);
                     out.specular = b.create("ssaa.specular", w, h, kHdrFormat, Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors()
                .sampled(0, p.image(hiColor).view())
                .sampled(1, p.image(depth).view())
                .sampled(2, p.image(normal).view())
                .sampled(3, p.image(material).view())
                .storage(4, p.image(out.hdr).view())
                .storage(5, p.image(out.depth).view())
                .storage(6, p.image(out.normal).view())
                .storage(7, p.image(out.material).view())
                .sampled(8, p.image(velocity).view())
                .storage(9, p.image(out.velocity).view())
                .sampled(10, p.image(specular).view())
                .storage(11, p.image(out.specular).view())
                .push(*ctx, p.cmd, pipe);
            gpu::pushConstants(p.cmd, pipe, Push{{w, h}, k});
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

}  // namespace afterglow::render
