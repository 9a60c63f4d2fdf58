// The lighting pass against the formulas, evaluated on the CPU at sampled pixels: a sphere lit by
// one point light, once with the thesis's Blinn-Phong and once with metallic-roughness GGX.
#include <glm/gtc/constants.hpp>

#include "core/math.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

constexpr int W = 96, H = 96;
const glm::vec3 kEye(0, 0, -5), kLight(2, 2, -3), kAlbedo(0.8f, 0.3f, 0.2f);

Json sphereScene(const Json& material) {
    return {{"models", {{{"shape", "sphere"}, {"scale", 2.0}, {"segments", 128}, {"material", material}}}},
            {"lights", {{{"type", "point"}, {"position", {kLight.x, kLight.y, kLight.z}}, {"falloff", "none"}, {"intensity", 1.0}}}},
            {"environment", {{"color", {0, 0, 0}}, {"background", false}, {"ibl", false}}},
            {"camera", {{"position", {kEye.x, kEye.y, kEye.z}}, {"target", {0, 0, 0}}, {"fov", 45.0}}},
            {"render", {{"ambient", 0.2}}}};
}

// Ray through the pixel centre hits the unit sphere at the origin?
bool hitSphere(const Rendered& r, int x, int y, glm::vec3& p) {
    glm::mat4 inv = glm::inverse(r.proj * r.view);
    glm::vec2 ndc((x + 0.5f) / W * 2 - 1, (y + 0.5f) / H * 2 - 1);
    glm::vec4 far = inv * glm::vec4(ndc, 0.5f, 1);
    glm::vec3 d = glm::normalize(glm::vec3(far) / far.w - kEye);
    float b = glm::dot(kEye, d), c = glm::dot(kEye, kEye) - 1.0f, disc = b * b - c;
    if (disc < 0) return false;
    p = kEye + d * (-b - std::sqrt(disc));
    return true;
}

float ggxD(float NoH, float a) {
    float a2 = a * a, d = NoH * NoH * (a2 - 1) + 1;
    return a2 / (glm::pi<float>() * d * d);
}

// Height-correlated Smith (Heitz 2014, eq. 99, divided by 4 NoL NoV).
float smithV(float NoV, float NoL, float a) {
    float a2 = a * a;
    float lv = NoL * std::sqrt(NoV * NoV * (1 - a2) + a2), ll = NoV * std::sqrt(NoL * NoL * (1 - a2) + a2);
    return 0.5f / (lv + ll);
}

struct Stats {
    int compared = 0, within = 0;
    double sumRel = 0;
};

template <class F>
Stats compare(const Rendered& r, F expected) {
    Stats s;
    for (int y = 1; y < H; y += 2)
        for (int x = 1; x < W; x += 2) {
            glm::vec3 p;
            if (!hitSphere(r, x, y, p)) continue;
            glm::vec3 N = glm::normalize(p), V = glm::normalize(kEye - p);
            if (glm::dot(N, V) < 0.3f) continue;  // silhouettes: tessellation, not shading
            glm::vec3 want = expected(N, V, glm::normalize(kLight - p));
            glm::vec3 got = hdrAt(r.frame.hdr, x, y);
            float err = glm::length(got - want), mag = glm::length(want);
            s.compared++;
            s.sumRel += err / std::max(mag, 0.05f);
            if (err <= 0.04f * mag + 0.01f) s.within++;
        }
    return s;
}

}  // namespace

class Lighting : public GpuTest {};

TEST_F(Lighting, BlinnPhongSphereMatchesFormula) {
    Rendered r = renderDoc(
        sphereScene({{"model", "blinn_phong"}, {"base_color", {kAlbedo.x, kAlbedo.y, kAlbedo.z}}, {"shininess", 32.0}, {"specular", 1.0}}),
        W, H);
    Stats s = compare(r, [](glm::vec3 N, glm::vec3 V, glm::vec3 L) {
        // The thesis's model: texel * (ambient + diffuse) + white specular.
        float NoL = glm::dot(N, L);
        glm::vec3 c = kAlbedo * 0.2f;
        if (NoL > 0) {
            glm::vec3 Hv = glm::normalize(L + V);
            c += kAlbedo * NoL + glm::vec3(std::pow(std::max(glm::dot(N, Hv), 0.0f), 32.0f));
        }
        return c;
    });
    ASSERT_GT(s.compared, 300);
    EXPECT_GE(s.within, int(0.97 * s.compared)) << s.within << " of " << s.compared << " within tolerance";
    EXPECT_LT(s.sumRel / s.compared, 0.02);
}

TEST_F(Lighting, GgxSphereMatchesFormula) {
    const float rough = 0.5f, a = rough * rough;
    Json doc = sphereScene(
        {{"model", "metallic_roughness"}, {"base_color", {kAlbedo.x, kAlbedo.y, kAlbedo.z}}, {"roughness", rough}, {"metallic", 0.0}});
    doc["render"]["ambient"] = 0.0;
    Rendered r = renderDoc(doc, W, H);
    Stats s = compare(r, [&](glm::vec3 N, glm::vec3 V, glm::vec3 L) {
        float NoL = glm::dot(N, L);
        if (NoL <= 0) return glm::vec3(0);
        glm::vec3 Hv = glm::normalize(L + V);
        float NoV = glm::dot(N, V), NoH = glm::dot(N, Hv), VoH = glm::dot(V, Hv);
        glm::vec3 F = glm::vec3(0.04f) + (1.0f - glm::vec3(0.04f)) * std::pow(1 - VoH, 5.0f);
        glm::vec3 spec = ggxD(NoH, a) * smithV(NoV, NoL, a) * F;
        glm::vec3 diffuse = (1.0f - F) * kAlbedo / glm::pi<float>();
        return (diffuse + spec) * NoL;
    });
    ASSERT_GT(s.compared, 300);
    EXPECT_GE(s.within, int(0.97 * s.compared)) << s.within << " of " << s.compared << " within tolerance";
    EXPECT_LT(s.sumRel / s.compared, 0.02);
}

// The GPU's transforms agree with the CPU's: a small emissive cube lands on the pixel that
// projectToPixel predicts.
TEST_F(Lighting, ProjectionPutsPointOnPredictedPixel) {
    const glm::vec3 where(1.2f, -0.7f, 1.0f);
    Json doc = {{"models",
                 {{{"shape", "box"},
                   {"position", {where.x, where.y, where.z}},
                   {"scale", 0.08},
                   {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1, 1, 1}}}}}}},
                {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                {"render", {{"ambient", 0.0}}},
                {"camera", {{"position", {0.5, 0.3, -4}}, {"target", {0, 0, 0}}, {"fov", 50.0}}}};
    Rendered r = renderDoc(doc, 128, 96);
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 128; ++x)
            if (hdrAt(r.frame.hdr, x, y).r > 0.5f) {
                sx += x + 0.5;
                sy += y + 0.5;
                n++;
            }
    ASSERT_GT(n, 0);
    glm::vec3 px = projectToPixel(r.proj * r.view, where, 128, 96);
    EXPECT_NEAR(sx / n, px.x, 0.75);
    EXPECT_NEAR(sy / n, px.y, 0.75);
}
