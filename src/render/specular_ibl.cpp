#include "render/specular_ibl.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/packing.hpp>

#include "core/file.h"
#include "core/ggx.h"
#include "core/log.h"
#include "gpu/pipeline.h"
#include "render/ibl_push.hlsli"

namespace afterglow::render {

constexpr double kPi = 3.14159265358979323846;

glm::vec2 dfgAt(float NoVf, float roughness, uint32_t samples) {
    // In the frame n = +z, v in the xz plane. With h drawn from D(h)(n·h), the estimator of
    // ∫ f·(n·l) dl is V·F·(n·l)·4(v·h)/(n·h); F = f0 + (1 - f0)·Fc splits it into f0·A + B.
    const double NoV = std::max(double(NoVf), 1e-4), a = std::max(double(roughness) * roughness, 2e-3);
    const glm::dvec3 v(std::sqrt(1.0 - NoV * NoV), 0.0, NoV);
    double A = 0, B = 0;
    for (glm::vec2 u : hammersley(int(samples))) {
        glm::dvec3 h = ggxHalfVector(glm::dvec2(u), a);
        double VoH = glm::dot(v, h);
        glm::dvec3 l = 2.0 * VoH * h - v;
        if (l.z <= 0.0 || VoH <= 0.0) continue;
        double g = smithVisibility(NoV, l.z, a) * l.z * 4.0 * VoH / h.z;
        double fc = std::pow(1.0 - VoH, 5.0);
        A += (1.0 - fc) * g;
        B += fc * g;
    }
    return glm::vec2(float(A / samples), float(B / samples));
}

std::vector<glm::vec2> computeDfg(uint32_t size, uint32_t samples) {
    std::vector<glm::vec2> t(size_t(size) * size);
    for (uint32_t j = 0; j < size; ++j)
        for (uint32_t i = 0; i < size; ++i) t[size_t(j) * size + i] = dfgAt((i + 0.5f) / size, (j + 0.5f) / size, samples);
    return t;
}

gpu::Image prefilterEnvironment(gpu::Context& ctx, gpu::ShaderCompiler& sc, const gpu::Image& box, uint32_t samples) {
    gpu::ImageDesc d = box.desc();
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image out(ctx, d);
    using Push = shader::IblPrefilterPush;
    gpu::Pipeline pipe =
        gpu::Pipeline::compute(ctx, sc, {"render/ibl_prefilter.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    gpu::Samplers samplers(ctx);  // kept until the work below is done
    const float texelAngle = float(2.0 * kPi * kPi / (double(d.width) * d.height));
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, out, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
        gpu::bindPipeline(cmd, pipe);
        for (uint32_t m = 0; m < d.mips; ++m) {
            uint32_t w = std::max(1u, d.width >> m), h = std::max(1u, d.height >> m);
            float roughness = d.mips > 1 ? float(m) / float(d.mips - 1) : 0.0f;
            gpu::Descriptors()
                .sampled(0, box.view())
                .sampler(1, samplers.linearWrapU.handle())
                .storage(2, out.mipView(m))
                .push(ctx, cmd, pipe);
            Push push{{w, h}, roughness, samples, texelAngle, float(d.mips), 0, 0};
            gpu::pushConstants(cmd, pipe, &push, sizeof(push));
            gpu::dispatch2D(cmd, w, h);
        }
        gpu::imageBarrier(cmd, out, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_GENERAL,
                          VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    });
    return out;
}

namespace {

namespace fs = std::filesystem;

// Where prefiltered maps are kept: $AFTERGLOW_IBL_CACHE, else beside the shader cache.
fs::path iblCacheDir() {
    if (const char* dir = std::getenv("AFTERGLOW_IBL_CACHE")) return dir;
    return userCacheDir("ibl");
}

// Bytes of every mip of an RGBA16F image, mip 0 first.
size_t chainBytes(const gpu::ImageDesc& d) {
    size_t n = 0;
    for (uint32_t m = 0; m < d.mips; ++m) n += size_t(std::max(1u, d.width >> m)) * std::max(1u, d.height >> m) * 8;
    return n;
}

// Copies every mip between `img` (READ_ONLY_OPTIMAL before and after) and `buf`, packed mip after mip.
void copyChain(gpu::Context& ctx, gpu::Image& img, gpu::Buffer& buf, bool toImage) {
    const gpu::ImageDesc& d = img.desc();
    std::vector<VkBufferImageCopy> regions;
    VkDeviceSize offset = 0;
    for (uint32_t m = 0; m < d.mips; ++m) {
        VkBufferImageCopy c{};
        c.bufferOffset = offset;
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, 1};
        c.imageExtent = {std::max(1u, d.width >> m), std::max(1u, d.height >> m), 1};
        offset += VkDeviceSize(c.imageExtent.width) * c.imageExtent.height * 8;
        regions.push_back(c);
    }
    VkImageLayout during = toImage ? VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    VkAccessFlags2 access = toImage ? VK_ACCESS_2_TRANSFER_WRITE_BIT : VK_ACCESS_2_TRANSFER_READ_BIT;
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COPY_BIT, access,
                          toImage ? VK_IMAGE_LAYOUT_UNDEFINED : VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL, during);
        if (toImage) vkCmdCopyBufferToImage(cmd, buf.handle(), img.handle(), during, uint32_t(regions.size()), regions.data());
        else vkCmdCopyImageToBuffer(cmd, img.handle(), during, buf.handle(), uint32_t(regions.size()), regions.data());
        gpu::imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_COPY_BIT, access, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, during, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    });
}

// The prefiltered chain of `g.env` from the disk cache, or made and then kept there. The key
// covers the map's pixels, the sample count and the prefilter's SPIR-V (a changed shader is a
// new key).
gpu::Image cachedPrefilter(gpu::Context& ctx, gpu::ShaderCompiler& sc, const Scene& scene, const gpu::Image& box) {
    const uint32_t samples = uint32_t(scene.render.iblSamples);
    const std::vector<float>& px = scene.environment.image.f32;
    uint64_t key = hash64({reinterpret_cast<const char*>(px.data()), px.size() * sizeof(float)});
    std::vector<uint32_t> spirv = sc.compile({"render/ibl_prefilter.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}});
    key = hash64({reinterpret_cast<const char*>(spirv.data()), spirv.size() * 4}, key);
    key = hash64(fmt::format("{}x{}:{}", box.desc().width, box.desc().height, samples), key);
    const fs::path dir = iblCacheDir(), file = dir.empty() ? fs::path() : dir / fmt::format("{:016x}.ggx", key);
    gpu::ImageDesc d = box.desc();
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    const size_t bytes = chainBytes(d);
    std::error_code ec;
    if (!file.empty() && fs::is_regular_file(file, ec) && fs::file_size(file, ec) == bytes) {
        std::vector<uint8_t> data = readBinaryFile(file);
        gpu::Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
        staging.write(data.data(), bytes);
        gpu::Image img(ctx, d);
        copyChain(ctx, img, staging, true);
        return img;
    }
    gpu::Image img = prefilterEnvironment(ctx, sc, box, samples);
    if (!file.empty()) {
        gpu::Buffer readback(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        copyChain(ctx, img, readback, false);
        try {
            writeCacheFile(file, std::span(static_cast<const uint8_t*>(readback.mapped()), bytes));
        } catch (const Error& e) { log::warn("prefiltered environment not cached: {}", e.what()); }
    }
    return img;
}

}  // namespace

void prepareSpecularIbl(gpu::Context& ctx, gpu::ShaderCompiler& sc, const Scene& scene, SceneGpu& g) {
    gpu::ImageDesc d;
    d.format = VK_FORMAT_R16G16_SFLOAT;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    std::vector<uint32_t> texels(1, 0);
    if (scene.render.iblSpecular == IblSpecular::ggx) {
        // Computed once per process: 64² entries of 256 samples take a few ms.
        static const std::vector<glm::vec2> dfg = computeDfg(kDfgSize, 256);
        d.width = d.height = kDfgSize;
        texels.resize(dfg.size());
        for (size_t i = 0; i < dfg.size(); ++i) texels[i] = glm::packHalf2x16(dfg[i]);
        if (!scene.environment.image.empty()) g.envSpecular = cachedPrefilter(ctx, sc, scene, g.env);
    }
    g.dfg = gpu::Image(ctx, d);
    gpu::uploadImage(ctx, g.dfg, {reinterpret_cast<const uint8_t*>(texels.data()), texels.size() * 4});
}

}  // namespace afterglow::render
