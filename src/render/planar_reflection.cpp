#include "render/planar_reflection.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/ggx.h"
#include "post/pyramid.h"
#include "render/planar_resolve_push.hlsli"
#include "render/visibility.h"

namespace afterglow::render {

using graph::PassKind;
using graph::ResourceId;
using graph::Usage;
using shader::FrameConstants;

glm::mat4 planeReflection(glm::vec3 n, float offset) {
    glm::mat4 m(1.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) m[c][r] -= 2.0f * n[r] * n[c];
    for (int r = 0; r < 3; ++r) m[3][r] = 2.0f * offset * n[r];
    return m;
}

glm::vec4 reflectionPlane(const RenderSettings& rs) {
    float len = glm::length(rs.planarNormal);
    if (!(len > 1e-6f)) throw Error("render.planar_normal", "the reflecting plane's normal is zero");
    glm::vec3 n = rs.planarNormal / len;
    return {n, -rs.planarOffset / len};
}

glm::uvec2 mirrorSize(glm::uvec2 scene, const RenderSettings& rs) {
    auto scaled = [&](uint32_t n) { return std::max(1u, uint32_t(std::lround(float(n) * rs.planarScale))); };
    return {scaled(scene.x), scaled(scene.y)};
}

FrameConstants mirrorFrameConstants(const FrameConstants& f, const RenderSettings& rs, glm::uvec2 size) {
    const glm::vec4 plane = reflectionPlane(rs);
    const glm::mat4 mirror = planeReflection(glm::vec3(plane), -plane.w);
    // The y flip undoes the mirror's change of winding; the image comes out upside down.
    const glm::mat4 flipY = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, -1.0f, 1.0f));
    FrameConstants m = f;
    m.view = f.view * mirror;
    m.invView = mirror * f.invView;
    m.proj = flipY * f.proj;
    m.invProj = glm::inverse(m.proj);
    m.viewProj = m.proj * m.view;
    m.viewProjUnjittered = m.prevViewProjUnjittered = m.viewProj;  // nothing reads its motion
    m.shadowFromView = f.shadowFromView * f.view * m.invView;
    m.viewport = {float(size.x), float(size.y), 1.0f / float(size.x), 1.0f / float(size.y)};
    m.cameraPosWorld = mirror * f.cameraPosWorld;
    uint32_t flags = (uint32_t(f.envParams.w) & ~shader::ENV_BACKGROUND) | shader::ENV_COVERAGE;
    m.envParams.w = float(flags);
    m.counts.y = m.counts.z = 1;  // one sample, no supersampling
    // Keep what lies on the plane's front side, in the mirrored view's space.
    m.clipPlane = glm::transpose(m.invView) * plane;
    m.reflectionPlane = glm::vec4(0.0f);
    return m;
}

namespace {

// The resolve: the mirrored image onto the camera's pixels that lie on the plane.
ResourceId addResolvePass(ScenePassContext& sp, const LitFrame& camera, ResourceId mirrorDepth, const post::ColorPyramid& mirror,
                          glm::uvec2 size, glm::uvec2 mirrorSize) {
    using Push = shader::PlanarResolvePush;
    const gpu::Pipeline& pipe = sp.pipelines.compute(
        {"render/planar_resolve.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {{"SAMPLES", std::to_string(sp.scene.render.planarSamples)}}},
        sizeof(Push));
    gpu::Context* ctx = &sp.ctx;
    const SceneGpu* sg = &sp.gpu;
    VkSampler envSampler = sp.samplers.linearWrapU.handle(), linear = sp.samplers.linearClamp.handle();
    // A surface within this fraction of its distance from the plane lies on it: the depth
    // buffer's error at a grazing view, well under the gap to anything resting on the plane.
    const Push push{{size.x, size.y}, {mirrorSize.x, mirrorSize.y}, float(mirror.levels), kGlossyConeSlope, 2e-3f};
    const ResourceId depth = camera.depth, normal = camera.normal, material = camera.material, color = mirror.image;
    ResourceId out = -1;
    sp.graph
        .addPass("planar.resolve", PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     for (ResourceId r : {depth, normal, material, color, mirrorDepth}) b.read(r);
                     out = b.create("planar.reflection", size.x, size.y, kHdrFormat, Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors()
                .uniform(0, sg->camera.frameUbo.handle())
                .sampled(1, p.image(depth).view())
                .sampled(2, p.image(normal).view())
                .sampled(3, p.image(material).view())
                .sampled(4, p.image(color).view())
                .sampled(5, p.image(mirrorDepth).view())
                .sampled(6, sg->specularView())
                .sampler(7, envSampler)
                .sampler(8, linear)
                .storage(9, p.image(out).view())
                .push(*ctx, p.cmd, pipe);
            gpu::pushConstants(p.cmd, pipe, push);
            gpu::dispatch2D(p.cmd, size.x, size.y);
        });
    return out;
}

}  // namespace

ResourceId addPlanarReflection(ScenePassContext& sp, post::PostState& state, post::FrameInputs& planar, const LitFrame& camera,
                               ResourceId shadow, glm::uvec2 size, Geometry path) {
    const glm::uvec2 ms = mirrorSize(size, sp.scene.render);
    FrameShape shape;
    shape.width = shape.renderWidth = ms.x;
    shape.height = shape.renderHeight = ms.y;
    ScenePassContext mirror = sp;
    mirror.view = &sp.gpu.mirror;
    mirror.prefix = "planar.";
    GBuffer g = addMirrorSurfacePasses(mirror, shape, path);
    ResourceId noOcclusion = sp.graph.import("planar.ao.none", sp.gpu.white, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    LitFrame lit = addLightingPass(mirror, shape, g, shadow, noOcclusion);
    // Its mean pyramid to the level of one texel's width: the blur of the roughest lobe.
    planar = post::FrameInputs{};
    planar.width = ms.x;
    planar.height = ms.y;
    post::PostContext pc{sp.ctx, state, sp.pipelines, sp.samplers, sp.graph, planar, nullptr};
    post::Pyramids pyramid = post::addPyramids(pc, 0, lit.hdr, post::colorPyramidLevels(ms.x, ms.y, 16), "planar.pyramid");
    return addResolvePass(sp, camera, g.depth, pyramid.color, size, ms);
}

}  // namespace afterglow::render
