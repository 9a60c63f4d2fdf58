#include "post/fog.h"

#include <cmath>

#include "post/fog_push.hlsli"

namespace afterglow::post {

float fogTransmittance(const FogSettings& s, float distance, float dirY, float cameraY) {
    double L = std::max(double(distance) - s.start, 0.0), a = double(s.heightFalloff) * dirY, x = a * L;
    double shape = std::abs(x) < 1e-4 ? 1.0 - 0.5 * x : (1.0 - std::exp(-x)) / x;
    double tau = s.density * std::exp(-double(s.heightFalloff) * (cameraY - s.height)) * std::exp(-a * s.start) * L * shape;
    return float(std::max(std::exp(-tau), 1.0 - s.maxOpacity));
}

namespace {

shader::FogPush fogPush(const FogSettings& s, const FrameInputs& f) {
    shader::FogPush p{};
    p.proj = {f.proj[0][0], f.proj[1][1], f.proj[2][2], f.proj[3][2]};
    const glm::mat4& m = f.invView;  // columns; the shader wants the rotation's rows, w the camera
    p.invView0 = {m[0][0], m[1][0], m[2][0], m[3][0]};
    p.invView1 = {m[0][1], m[1][1], m[2][1], m[3][1]};
    p.invView2 = {m[0][2], m[1][2], m[2][2], m[3][2]};
    p.fog = {s.density, s.heightFalloff, s.height, 1.0f - s.maxOpacity};
    bool useMap = s.colorMode == FogColorMode::environment && f.envHasMap;
    glm::vec3 c = s.colorMode == FogColorMode::constant ? s.color : f.envColor * f.envIntensity;
    p.color = glm::vec4(c, useMap ? 1.0f : 0.0f);
    p.env = {f.envIntensity, f.envRotation, s.environmentBlur * std::max(f.envMips - 1.0f, 0.0f), s.sky ? s.skyDistance : 0.0f};
    p.size = {f.width, f.height};
    p.start = s.start;
    return p;
}

}  // namespace

graph::ResourceId addFog(PostContext& pc, graph::ResourceId hdr, const FogSettings& s) {
    using Push = shader::FogPush;
    const FrameInputs& f = pc.frame;
    const uint32_t w = f.width, h = f.height;
    const gpu::Pipeline& pipe = pc.pipelines.compute({"post/fog.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    gpu::Context* ctx = &pc.ctx;
    VkSampler envSampler = pc.samplers.linearWrapU.handle();
    VkImageView env = f.envMap;
    graph::ResourceId depth = f.depth, out = -1;
    const FogSettings* sp = &s;
    const FrameInputs* fp = &pc.frame;
    pc.graph
        .addPass("fog", graph::PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     b.read(hdr);
                     b.read(depth);
                     out = b.create("fog.hdr", w, h, VK_FORMAT_R16G16B16A16_SFLOAT, graph::Usage::StorageWrite);
                 })
        .execute([=, &pipe](graph::PassContext& p) {
            gpu::bindPipeline(p.cmd, pipe);
            gpu::Descriptors()
                .sampled(0, p.image(hdr).view())
                .sampled(1, p.image(depth).view())
                .sampled(2, env)
                .sampler(3, envSampler)
                .storage(4, p.image(out).view())
                .push(*ctx, p.cmd, pipe);
            Push push = fogPush(*sp, *fp);
            gpu::pushConstants(p.cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(p.cmd, w, h);
        });
    return out;
}

Effect fogEffect() {
    return makeEffect<FogSettings>("fog", Stage::Hdr, "distance and height fog from depth (exponential, closed-form height integral)", "",
                                   addFog);
}

}  // namespace afterglow::post
