// The split-sum image-based light (render/specular_ibl.h): the DFG table is a mirror's Fresnel at
// roughness 0, never more than the light it receives, and agrees with an independent estimate of
// the same integral; the GGX-prefiltered map equals the map at roughness 0 and, at roughness 0.25,
// 0.5 and 1, the GGX-weighted integral of the map computed on the CPU texel by texel.
#include "render/specular_ibl.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/packing.hpp>

#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

double ggxD(double NoH, double a) {
    double a2 = a * a, d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

// ∫ f(v, l)·(n·l) dl with F = f0 + (1 - f0)(1 - v·h)^5 split as f0·A + B, by a stratified grid
// over the hemisphere in (cos θ, φ): uniform in solid angle, independent of the table's GGX
// importance sampling. Height-correlated Smith (Heitz 2014), as lighting uses.
glm::dvec2 dfgByHemisphere(double NoV, double roughness, int n) {
    double a = std::max(roughness * roughness, 2e-3), a2 = a * a;
    glm::dvec3 v(std::sqrt(1 - NoV * NoV), 0, NoV);
    glm::dvec2 sum(0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double c = (i + 0.5) / n, phi = 2 * kPi * (j + 0.5) / n, s = std::sqrt(1 - c * c);
            glm::dvec3 l(s * std::cos(phi), s * std::sin(phi), c), h = glm::normalize(v + l);
            double gv = c * std::sqrt(NoV * NoV * (1 - a2) + a2), gl = NoV * std::sqrt(c * c * (1 - a2) + a2);
            double f = ggxD(h.z, a) * 0.5 / (gv + gl) * c, fc = std::pow(1 - glm::dot(v, h), 5.0);
            sum += f * glm::dvec2(1 - fc, fc);
        }
    return sum * (2 * kPi / (double(n) * n));  // dΩ = d(cos θ) dφ
}

// The direction of equirect texel centre (x, y) of a w×h image (common/frame.hlsli's mapping).
glm::dvec3 directionOf(double x, double y, double w, double h) {
    double phi = ((x + 0.5) / w - 0.5) * 2 * kPi, theta = (y + 0.5) / h * kPi;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

// A sky: a soft gradient and one bright blob, RGBA.
std::vector<float> skyImage(int w, int h) {
    std::vector<float> px(size_t(w) * h * 4);
    const glm::dvec3 sun = glm::normalize(glm::dvec3(0.4, 0.5, 0.7));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::dvec3 d = directionOf(x, y, w, h);
            double blob = 40.0 * std::exp(-(1.0 - glm::dot(d, sun)) / 0.01), base = 0.5 + 0.4 * d.y;
            float* p = &px[(size_t(y) * w + x) * 4];
            p[0] = float(base + blob), p[1] = float(base * 0.8 + blob * 0.9), p[2] = float(0.3 + 0.2 * d.x), p[3] = 1.0f;
        }
    return px;
}

// Karis 2013's prefilter at direction n as an integral over the map's texels: the average of
// L(l)·(n·l) weighted by the GGX lobe about n (v = n), ∫ L (n·l) D(h) dl / ∫ (n·l) D(h) dl.
glm::dvec3 prefilteredByTexels(const std::vector<float>& sky, int w, int h, glm::dvec3 n, double roughness) {
    double a = roughness * roughness;
    glm::dvec3 sum(0.0);
    double weight = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::dvec3 l = directionOf(x, y, w, h);
            double NoL = glm::dot(n, l);
            if (NoL <= 0) continue;
            double dOmega = std::sin((y + 0.5) / h * kPi), k = NoL * ggxD(glm::dot(n, glm::normalize(n + l)), a) * dOmega;
            const float* p = &sky[(size_t(y) * w + x) * 4];
            sum += k * glm::dvec3(p[0], p[1], p[2]);
            weight += k;
        }
    return sum / weight;
}

// Mip `m` of an RGBA16F image in READ_ONLY_OPTIMAL, as floats.
std::vector<float> readMip(gpu::Image& img, uint32_t m) {
    gpu::Context& ctx = context();
    uint32_t w = std::max(1u, img.desc().width >> m), h = std::max(1u, img.desc().height >> m);
    gpu::Buffer buf(ctx, size_t(w) * h * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                          VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        VkBufferImageCopy c{};
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, 1};
        c.imageExtent = {w, h, 1};
        vkCmdCopyImageToBuffer(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.handle(), 1, &c);
        gpu::imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    });
    const uint16_t* p = static_cast<const uint16_t*>(buf.mapped());
    std::vector<float> out(size_t(w) * h * 4);
    for (size_t i = 0; i < out.size(); ++i) out[i] = glm::unpackHalf1x16(p[i]);
    return out;
}

}  // namespace

TEST(DfgTable, IsAMirrorsFresnelAtRoughnessZero) {
    for (float NoV : {0.05f, 0.3f, 0.7f, 1.0f}) {
        glm::vec2 ab = render::dfgAt(NoV, 0.0f, 256);
        float fc = std::pow(1.0f - NoV, 5.0f);
        EXPECT_NEAR(ab.x, 1.0f - fc, 0.01f) << NoV;
        EXPECT_NEAR(ab.y, fc, 0.01f) << NoV;
    }
}

TEST(DfgTable, NeverReflectsMoreThanItReceivesAndDarkensWithRoughness) {
    std::vector<glm::vec2> t = render::computeDfg(16, 256);
    for (const glm::vec2& ab : t) EXPECT_LE(ab.x + ab.y, 1.0f + 1e-3f);
    // Along the roughness axis at n·v = 0.5: single scattering loses energy as roughness grows.
    for (uint32_t j = 1; j < 16; ++j) {
        glm::vec2 a = t[(j - 1) * 16 + 7], b = t[j * 16 + 7];
        EXPECT_LE(b.x + b.y, a.x + a.y + 2e-3f) << "row " << j;
    }
}

TEST(DfgTable, AgreesWithAnIndependentHemisphereIntegral) {
    for (auto [NoV, r] : {std::pair{0.5, 0.5}, std::pair{0.9, 0.35}, std::pair{0.2, 1.0}, std::pair{0.7, 0.75}}) {
        glm::vec2 ab = render::dfgAt(float(NoV), float(r), 4096);
        glm::dvec2 ref = dfgByHemisphere(NoV, r, 1024);
        EXPECT_NEAR(ab.x, ref.x, 0.01) << "A at n·v " << NoV << ", roughness " << r;
        EXPECT_NEAR(ab.y, ref.y, 0.01) << "B at n·v " << NoV << ", roughness " << r;
    }
}

class Ibl : public GpuTest {};

TEST_F(Ibl, PrefilteredMapMatchesTheGgxIntegralOfTheMap) {
    const int W = 256, H = 128;  // 9 mips: roughness 0.25, 0.5 and 1 are mips 2, 4 and 8
    std::vector<float> sky = skyImage(W, H);
    gpu::ImageDesc d;
    d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    d.width = W, d.height = H;
    d.mips = gpu::mipCount(W, H);
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image box(context(), d);
    std::vector<uint16_t> half(sky.size());
    for (size_t i = 0; i < sky.size(); ++i) half[i] = glm::packHalf1x16(sky[i]);
    gpu::uploadImage(context(), box, {reinterpret_cast<const uint8_t*>(half.data()), half.size() * 2});
    gpu::Image pre = render::prefilterEnvironment(context(), compiler(), box, 256);
    ASSERT_EQ(pre.desc().mips, 9u);

    std::vector<float> mip0 = readMip(pre, 0), source = readMip(box, 0);
    EXPECT_EQ(mip0, source) << "roughness 0 is the map itself";
    // Each mip's texels toward the blob (peak 40), beside it and away from it. Measured on
    // lavapipe: within 1.6% at the blob and 0.014 elsewhere; the tolerance, 3% + 0.02, leaves room
    // for the filtered importance sampling (its samples read the box chain's blurrier mips) and
    // the 256 samples' noise, and a prefilter with the wrong lobe width fails it at the blob.
    for (uint32_t m : {2u, 4u, 8u}) {
        const double roughness = m / 8.0;
        const int w = std::max(1, W >> m), h = std::max(1, H >> m);
        std::vector<float> got = readMip(pre, m);
        for (auto [fx, fy] :
             {std::pair{0.917, 0.324}, std::pair{0.94, 0.36}, std::pair{0.75, 0.5}, std::pair{0.1, 0.8}, std::pair{0.3, 0.45}}) {
            int x = std::min(w - 1, int(fx * w)), y = std::min(h - 1, int(fy * h));
            glm::dvec3 want = prefilteredByTexels(sky, W, H, directionOf(x, y, w, h), roughness);
            const float* g = &got[(size_t(y) * w + x) * 4];
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(g[c], want[c], 0.03 * want[c] + 0.02)
                    << "roughness " << roughness << " texel " << x << "," << y << " channel " << c;
        }
    }
}

TEST_F(Ibl, TheDiskCacheGivesThePrefilterItStored) {
    test::TempDir dir;
    ::setenv("AFTERGLOW_IBL_CACHE", dir.path.string().c_str(), 1);
    Rendered first = renderDoc(demoSceneDocument(), 48, 27);
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.path().extension() == ".ggx";
    EXPECT_EQ(files, 1u) << "the first load prefilters and keeps the result";
    Rendered second = renderDoc(demoSceneDocument(), 48, 27);
    ::unsetenv("AFTERGLOW_IBL_CACHE");
    EXPECT_EQ(first.frame.hdr.f32, second.frame.hdr.f32) << "the cached chain is the one made";
}
