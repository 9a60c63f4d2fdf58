#include "post/grading.h"

#include <fmt/format.h>

#include <filesystem>

#include "asset/cube_lut.h"

namespace afterglow::post {

glm::vec2 planckianXy(float kelvin) {
    // Kim et al. 2002 (US patent 7,024,034), the cubic fits of the Planckian locus, 1667..25000 K.
    double t = glm::clamp(double(kelvin), 1667.0, 25000.0), t2 = t * t, t3 = t2 * t;
    double x = t <= 4000.0 ? -0.2661239e9 / t3 - 0.2343589e6 / t2 + 0.8776956e3 / t + 0.179910
                           : -3.0258469e9 / t3 + 2.1070379e6 / t2 + 0.2226347e3 / t + 0.240390;
    double x2 = x * x, x3 = x2 * x;
    double y = t <= 2222.0   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
               : t <= 4000.0 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                             : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
    return {float(x), float(y)};
}

namespace {

// glm matrices are column-major: these are written as the transposes of the printed rows.
// Linear sRGB (D65) to CIE XYZ (IEC 61966-2-1).
const glm::mat3 kSrgbToXyz = glm::transpose(glm::mat3(0.4124f, 0.3576f, 0.1805f, 0.2126f, 0.7152f, 0.0722f, 0.0193f, 0.1192f, 0.9505f));
// XYZ to CAT16's cone space (Li et al. 2017, "Comprehensive color solutions: CAM16, CAT16, and CAM16-UCS").
const glm::mat3 kXyzToLms =
    glm::transpose(glm::mat3(0.401288f, 0.650173f, -0.051461f, -0.250268f, 1.204414f, 0.045854f, -0.002079f, 0.048952f, 0.953127f));

glm::vec3 lmsOfWhite(glm::vec2 xy) { return kXyzToLms * glm::vec3(xy.x / xy.y, 1.0f, (1.0f - xy.x - xy.y) / xy.y); }

}  // namespace

glm::mat3 whiteBalance(float temperature, float tint) {
    glm::vec2 from = planckianXy(temperature) + glm::vec2(0.0f, 0.05f * tint);  // tint: off the locus toward green
    glm::vec3 gain = lmsOfWhite(planckianXy(6500.0f)) / lmsOfWhite(from);       // von Kries: scale each cone
    return glm::inverse(kSrgbToXyz) * glm::inverse(kXyzToLms) * glm::mat3(gain.x, 0, 0, 0, gain.y, 0, 0, 0, gain.z) * kXyzToLms *
           kSrgbToXyz;
}

namespace {

// params: [0..2] the rows of mixer × white balance, w: 2^exposure, contrast, saturation;
// [3] vibrance, tetrahedral; [4] lift, [5] 1/gamma, [6] gain. Read by shaders/post/grading.hlsli.
void gradingParams(const GradingSettings& s, const FrameInputs&, glm::vec4* out) {
    glm::mat3 mixer = glm::transpose(glm::mat3(s.mixerRed, s.mixerGreen, s.mixerBlue));
    glm::mat3 m = mixer * whiteBalance(s.temperature, s.tint);
    const float w[3] = {std::exp2(s.exposure), s.contrast, s.saturation};
    for (int row = 0; row < 3; ++row) out[row] = {m[0][row], m[1][row], m[2][row], w[row]};
    out[3] = {s.vibrance, s.interpolation == LutInterpolation::tetrahedral ? 1.0f : 0.0f, 0.0f, 0.0f};
    out[4] = glm::vec4(s.lift, 0.0f);
    out[5] = glm::vec4(1.0f / glm::max(s.gamma, glm::vec3(0.01f)), 0.0f);
    out[6] = glm::vec4(s.gain, 0.0f);
}

constexpr uint32_t kLargestLut = 128;  // its image is N × (N² + 1) texels; 128² + 1 fits every device's 2D limit

// The LUT as an image: texel (r, g + N·b) holds entry (r, g, b); the last row holds the domain's
// minimum and maximum. No LUT: a 1×1 image, which the shader skips.
std::vector<float> lutTexels(const CubeLut& lut) {
    const uint32_t n = lut.size;
    std::vector<float> t(size_t(n) * (n * n + 1) * 4, 0.0f);
    for (size_t i = 0; i < lut.table.size(); ++i) std::copy(&lut.table[i].x, &lut.table[i].x + 3, &t[i * 4]);
    float* last = &t[size_t(n) * n * n * 4];
    std::copy(&lut.domainMin.x, &lut.domainMin.x + 3, last);
    std::copy(&lut.domainMax.x, &lut.domainMax.x + 3, last + 4);
    return t;
}

std::vector<graph::ResourceId> gradingImages(PostContext& pc, const GradingSettings& s) {
    gpu::ImageDesc d{VK_FORMAT_R32G32B32A32_SFLOAT};
    if (s.lut.empty()) {
        const float none[4] = {0, 0, 0, 0};
        gpu::Image& img = pc.state.image("grading.lut.none", d, {reinterpret_cast<const uint8_t*>(none), sizeof(none)});
        return {pc.graph.import("grading.lut", img, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL)};
    }
    std::error_code ec;
    auto stamp = std::filesystem::last_write_time(s.lut.path, ec).time_since_epoch().count();
    std::string key = fmt::format("grading.lut:{}:{}", s.lut.path, stamp);  // an edited file is read again
    gpu::Image* img = pc.state.findImage(key);
    if (!img) {
        CubeLut lut = loadCubeLut(s.lut.path);
        if (lut.size > kLargestLut)
            throw Error(s.lut.path, fmt::format("LUT_3D_SIZE {} is larger than the {} afterglow applies", lut.size, kLargestLut));
        std::vector<float> texels = lutTexels(lut);
        d.width = lut.size;
        d.height = lut.size * lut.size + 1;
        img = &pc.state.image(key, d, {reinterpret_cast<const uint8_t*>(texels.data()), texels.size() * sizeof(float)});
    }
    return {pc.graph.import("grading.lut", *img, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL)};
}

}  // namespace

Effect gradingEffect() {
    Effect e = makePointwiseEffect<GradingSettings>(
        "grading", Stage::Display, "exposure, white balance, channel mixer, contrast, saturation, lift/gamma/gain and a .cube 3D LUT",
        "post/grading.hlsli", "grade", 7, gradingParams, {"GRADING_LUT_BINDING"}, gradingImages);
    return e;
}

}  // namespace afterglow::post
