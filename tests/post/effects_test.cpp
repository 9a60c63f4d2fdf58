// Facts about pixels for SSR, the lens flare and FXAA, and every on/off combination of the
// chain rendering cleanly.
#include <random>

#include "asset/image.h"
#include "core/math.h"
#include "render/specular_ibl.h"
#include "support/gpu_fixture.h"
#include "support/light_demo.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

Json only(const std::string& effect, Json settings = Json::object()) {
    Json post = Json::object();
    for (const char* e : {"ssr", "bloom", "lens_flare", "fxaa"}) post[e] = {{"enabled", effect == e}};
    if (post.contains(effect))
        for (auto& [k, v] : settings.items()) post[effect][k] = v;
    return post;
}

Json mirrorScene(const Json& post) {
    return {{"models",
             {{{"shape", "plane"},
               {"scale", 20.0},
               // A white metal: the split-sum weight of its reflection is about 1 at every angle.
               {"material", {{"base_color", {1, 1, 1}}, {"metallic", 1.0}, {"roughness", 0.0}, {"reflectivity", 1.0}}}},
              {{"shape", "box"},
               {"position", {0, 0.6, 0}},
               {"scale", 0.5},
               {"material", {{"base_color", {0, 0, 0}}, {"emissive", {2, 0, 0}}}}}}},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"render", {{"ambient", 0.0}}},
            {"camera", {{"position", {0, 1.5, -5}}, {"target", {0, 0.2, 0}}, {"fov", 45.0}}},
            {"post", post}};
}

}  // namespace

class Effects : public GpuTest {};

TEST_F(Effects, SsrPutsTheReflectionWhereGeometrySays) {
    const int W = 128, H = 96;
    for (const char* variant : {"linear", "dda", "hiz"}) {
        Rendered on = renderWithPost(mirrorScene(only("ssr", {{"variant", variant}})), W, H);
        glm::mat4 vp = on.proj * on.view;
        // The cube's centre mirrored in the floor (y = 0) is where its reflection must appear.
        glm::vec3 mirrored = projectToPixel(vp, {0, -0.6f, 0}, W, H);
        glm::vec3 c = hdrAt(on.frame.hdr, int(mirrored.x), int(mirrored.y));
        EXPECT_GT(c.r, 0.5f) << variant << ": red reflection at (" << mirrored.x << ", " << mirrored.y << ")";
        EXPECT_LT(c.g + c.b, 0.1f * c.r) << variant;
        // Off to the side of the mirror image the floor reflects the black sky.
        glm::vec3 side = projectToPixel(vp, {2.5f, -0.6f, 0}, W, H);
        EXPECT_LT(hdrAt(on.frame.hdr, int(side.x), int(side.y)).r, 0.1f) << variant;
    }
    Rendered off = renderWithPost(mirrorScene(only("none")), W, H);
    glm::vec3 mirrored = projectToPixel(off.proj * off.view, {0, -0.6f, 0}, W, H);
    EXPECT_LT(hdrAt(off.frame.hdr, int(mirrored.x), int(mirrored.y)).r, 0.05f) << "no reflection without SSR";
}

// A dielectric floor under a uniform sky: what the environment's specular light gives, per pixel.
Json skyFloor(const Json& post, glm::vec3 sky) {
    Json scene = mirrorScene(post);
    scene["models"] = {{{"shape", "plane"},
                        {"scale", 40.0},
                        {"material", {{"base_color", {0, 0, 0}}, {"metallic", 0.0}, {"roughness", 0.0}, {"reflectivity", 1.0}}}}};
    scene["environment"] = {{"color", {sky.x, sky.y, sky.z}}, {"ibl", true}, {"background", true}};
    return scene;
}

TEST_F(Effects, SsrWithNothingToHitLeavesTheImageAsItWas) {
    // The environment's specular light is in the lit image already: SSR (composite brdf) replaces
    // it only where its trace hits something, so a floor with nothing to reflect is unchanged.
    const int W = 96, H = 64;
    Rendered off = renderWithPost(skyFloor(only("none"), glm::vec3(0.6f, 0.7f, 0.9f)), W, H);
    Rendered on = renderWithPost(skyFloor(only("ssr"), glm::vec3(0.6f, 0.7f, 0.9f)), W, H);
    double worst = 0;
    for (size_t i = 0; i < on.frame.hdr.f32.size(); ++i)
        worst = std::max(worst, double(std::abs(on.frame.hdr.f32[i] - off.frame.hdr.f32[i])));
    EXPECT_LT(worst, 2e-3) << "the environment was added twice";
    Rendered mirror = renderWithPost(skyFloor(only("ssr", {{"composite", "mirror"}}), glm::vec3(0.6f, 0.7f, 0.9f)), W, H);
    double moved = 0;
    for (size_t i = 0; i < on.frame.hdr.f32.size(); ++i)
        moved = std::max(moved, double(std::abs(mirror.frame.hdr.f32[i] - off.frame.hdr.f32[i])));
    EXPECT_GT(moved, 0.1) << "the thesis's mirror blend replaces the lit floor by the sky: the test can tell";
}

TEST_F(Effects, AMirrorFloorReflectsTheSkyByFresnel) {
    // A black dielectric mirror (f0 0.04) under a sky of radiance 1: each floor pixel shows the
    // split sum's f0·A + B at its n·v, from F0 at normal incidence toward 1 at grazing.
    const int W = 96, H = 96;
    Json scene = skyFloor(only("none"), glm::vec3(1.0f));
    scene["camera"] = {{"position", {0, 4, -3}}, {"target", {0, 0, 1}}, {"fov", 60.0}};
    Rendered r = renderWithPost(scene, W, H);
    glm::mat4 inv = glm::inverse(r.proj * r.view);
    const glm::vec3 eye(0, 4, -3);
    int checked = 0;
    for (int y = H / 2; y < H; y += 8) {
        glm::vec4 far = inv * glm::vec4(0.0f, (y + 0.5f) / H * 2.0f - 1.0f, 0.5f, 1.0f);
        glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - eye);
        if (dir.y >= -1e-3f) continue;
        float NoV = -dir.y;  // the floor's normal is +y; v points back to the eye
        glm::vec2 ab = render::dfgAt(NoV, 0.0f, 1024);
        float want = 0.04f * ab.x + ab.y;
        EXPECT_NEAR(hdrAt(r.frame.hdr, W / 2, y).g, want, 0.03f * want + 2e-3f) << "row " << y << ", n·v " << NoV;
        ++checked;
    }
    EXPECT_GE(checked, 4);
}

TEST_F(Effects, MirrorFloorReflectsTheSkyWithinHalfAPixelOfWhereGeometrySays) {
    // A black sky with one bright spot, over a UV-mapped mirror plane with no normal map: the
    // spot's reflection must be centred where the view ray mirrored in the floor points at it.
    // With the 8-bit "flat" normal texel (128, 128, 255) decoded as a normal it sat 0.32° tilted
    // and the reflection moved by pixels.
    const int W = 320, H = 240, EW = 512, EH = 256;
    Image sky;
    sky.type = Image::Type::F32;
    sky.width = EW, sky.height = EH;
    sky.f32.assign(size_t(EW) * EH * 4, 0.0f);
    const int su = int(0.98 * EW), sv = int(0.40 * EH);  // in front of the camera, 18° above the horizon
    for (int y = sv - 1; y <= sv + 1; ++y)
        for (int x = su - 1; x <= su + 1; ++x)
            for (int c = 0; c < 4; ++c) sky.f32[(size_t(y) * EW + size_t(x)) * 4 + size_t(c)] = 50.0f;
    test::TempDir dir;
    writeExr(dir.path / "spot.exr", sky);
    // The spot's direction, as common/frame.hlsli's equirectUV inverts: u = atan2(x, -z)/2π + 1/2, v = acos(y)/π.
    float phi = (float(su) + 0.5f) / EW * 2.0f * float(M_PI) - float(M_PI), theta = (float(sv) + 0.5f) / EH * float(M_PI);
    glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
    Json scene = mirrorScene(only("none"));
    scene["models"] = {{{"shape", "plane"},
                        {"scale", 40.0},
                        {"material", {{"base_color", {1, 1, 1}}, {"metallic", 1.0}, {"roughness", 0.0}, {"reflectivity", 0.0}}}}};
    scene["environment"] = {{"path", (dir.path / "spot.exr").string()}, {"background", false}};
    Rendered r = renderWithPost(scene, W, H);
    glm::vec4 clip = r.proj * r.view * glm::vec4(d.x, -d.y, d.z, 0.0f);  // the mirrored direction, a point at infinity
    glm::vec2 want = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(W, H);
    glm::dvec2 sum(0.0);
    double weight = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double v = hdrAt(r.frame.hdr, x, y).r;
            sum += v * glm::dvec2(x + 0.5, y + 0.5), weight += v;
        }
    ASSERT_GT(weight, 1.0) << "the spot is reflected somewhere";
    glm::vec2 seen(sum / weight);
    EXPECT_LT(glm::length(seen - want), 0.5f) << "reflection at " << seen.x << "," << seen.y << ", geometry says " << want.x << ","
                                              << want.y;
}

namespace {

constexpr int FW = 128, FH = 96;
const glm::vec3 kLight(1.5f, 1.0f, 3.0f);

Json flareScene(bool flare, glm::vec3 light, bool occluder, bool lamp = false) {
    Json models = Json::array();
    if (lamp)  // a small emissive cube around the light, as in the demo: its own lamp must not hide it
        models.push_back(
            {{"shape", "box"}, {"position", {light.x, light.y, light.z}}, {"scale", 0.25}, {"material", {{"emissive", {5, 5, 5}}}}});
    if (occluder)  // a box on the line of sight, halfway to the light
        models.push_back({{"shape", "box"}, {"position", {light.x * 0.5, light.y * 0.5, (light.z - 5) * 0.5}}, {"scale", 0.6}});
    return {{"models", models},
            {"lights", {{{"type", "point"}, {"position", {light.x, light.y, light.z}}, {"intensity", 20.0}}}},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"camera", {{"position", {0, 0, -5}}, {"target", {0, 0, 0}}, {"fov", 60.0}}},
            {"post", only(flare ? "lens_flare" : "none", {{"variant", "sprites"}, {"intensity", 1.0}})}};
}

double flareEnergy(const Rendered& on, const Rendered& off) {
    double e = 0;
    for (size_t i = 0; i < on.frame.hdr.f32.size(); i += 4) e += std::abs(on.frame.hdr.f32[i] - off.frame.hdr.f32[i]);
    return e;
}

}  // namespace

TEST_F(Effects, LensFlareVisibleOccludedAndOffScreen) {
    Rendered off = renderWithPost(flareScene(false, kLight, false), FW, FH);
    Rendered on = renderWithPost(flareScene(true, kLight, false), FW, FH);
    double visible = flareEnergy(on, off);
    EXPECT_GT(visible, 10.0) << "flare visible with the light on screen";

    Rendered offOcc = renderWithPost(flareScene(false, kLight, true), FW, FH);
    Rendered occluded = renderWithPost(flareScene(true, kLight, true), FW, FH);
    EXPECT_LT(flareEnergy(occluded, offOcc), 0.01 * visible) << "gone behind an occluder";

    Rendered lampOff = renderWithPost(flareScene(false, kLight, false, true), FW, FH);
    Rendered lampOn = renderWithPost(flareScene(true, kLight, false, true), FW, FH);
    EXPECT_GT(flareEnergy(lampOn, lampOff), 0.5 * visible) << "the light's own lamp does not occlude it";

    glm::vec3 behind(0, 0, -8);  // behind the camera
    EXPECT_LT(
        flareEnergy(renderWithPost(flareScene(true, behind, false), FW, FH), renderWithPost(flareScene(false, behind, false), FW, FH)),
        0.01 * visible)
        << "gone with the light off screen";

    // Ghosts lie on the line from the light through the centre: ghost 2 (t = 2 × 0.4) is brighter
    // on the line than beside it.
    glm::vec3 lp = projectToPixel(on.proj * on.view, kLight, FW, FH);
    glm::vec2 light(lp.x, lp.y), centre(FW / 2.0f, FH / 2.0f);
    glm::vec2 dir = glm::normalize(centre - light), perp(-dir.y, dir.x);
    for (float t : {0.4f, 0.8f, 1.6f}) {
        glm::vec2 g = light + (centre - light) * t;
        glm::vec2 beside = g + perp * 20.0f;
        auto flareAt = [&](glm::vec2 p) {
            int x = std::clamp(int(p.x), 0, FW - 1), y = std::clamp(int(p.y), 0, FH - 1);
            return glm::length(hdrAt(on.frame.hdr, x, y) - hdrAt(off.frame.hdr, x, y));
        };
        EXPECT_GT(flareAt(g), 2.0f * flareAt(beside) + 1e-3f) << "ghost at t = " << t;
    }
}

TEST_F(Effects, LensFlareScreenVariantAddsLight) {
    Json scene = {{"models",
                   {{{"shape", "box"},
                     {"position", {1.2, 0.8, 0}},
                     {"scale", 0.3},
                     {"material", {{"base_color", {0, 0, 0}}, {"emissive", {30, 30, 30}}}}}}},
                  {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                  {"camera", {{"position", {0, 0, -5}}, {"target", {0, 0, 0}}}}};
    scene["post"] = only("none");
    Rendered off = renderWithPost(scene, FW, FH);
    scene["post"] = only("lens_flare", {{"variant", "screen"}, {"intensity", 1.0}});
    Rendered on = renderWithPost(scene, FW, FH);
    // Light appears on the opposite side of the centre from the bright source (mirrored ghosts).
    glm::vec3 src = projectToPixel(on.proj * on.view, {1.2f, 0.8f, 0}, FW, FH);
    double opposite = 0, same = 0;
    for (int y = 0; y < FH; ++y)
        for (int x = 0; x < FW; ++x) {
            double d = hdrAt(on.frame.hdr, x, y).g - hdrAt(off.frame.hdr, x, y).g;
            bool oppositeSide = (x - FW / 2.0) * (src.x - FW / 2.0) < 0;
            (oppositeSide ? opposite : same) += d;
        }
    EXPECT_GT(opposite + same, 1.0);
    EXPECT_GT(opposite, 0.2 * (opposite + same)) << "ghosts mirrored through the centre";
}

TEST_F(Effects, FxaaReducesEdgeErrorAgainstSupersampledReference) {
    auto edge = [](const std::string& aa, int factor, bool fxaa) {
        Json doc = {{"models",
                     {{{"shape", "box"},
                       {"rotation", {0, 0, 17}},
                       {"scale", {1.4, 1.0, 0.1}},
                       {"material", {{"base_color", {0, 0, 0}}, {"emissive", {1, 1, 1}}}}}}},
                    {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                    {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
                    {"render", {{"aa", aa}, {"ssaa_factor", factor}, {"ambient", 0.0}}},
                    {"post", only(fxaa ? "fxaa" : "none")}};
        return renderWithPost(doc, 64, 48).frame.ldr;
    };
    Image ref = edge("ssaa", 4, false), none = edge("none", 1, false), fx = edge("none", 1, true);
    auto err = [&](const Image& a) {
        double s = 0;
        for (size_t i = 0; i < a.u8.size(); i += 4) s += std::abs(int(a.u8[i]) - int(ref.u8[i]));
        return s / double(a.u8.size() / 4);
    };
    EXPECT_LT(err(fx), 0.8 * err(none)) << "fxaa " << err(fx) << " vs none " << err(none);
}

TEST_F(Effects, EveryOnOffCombinationRendersCleanly) {
    // The light demo (support/light_demo.h): the demo's render block and effects on a few shapes,
    // so each of the 160 graphs renders in milliseconds; what is checked is the graph, not the models.
    Scene scene = parseScene(Json::parse(test::kLightDemo), "");
    render::Renderer r(context(), compiler(), scene);
    render::FrameRequest req;
    req.width = 48;
    req.height = 27;
    const std::vector<std::string> effects = post::effectNames();  // every registered effect
    ASSERT_GE(effects.size(), 5u);
    // Every combination while there are few effects; beyond 8 (256 renders), each effect alone,
    // all but each, all, none and 128 combinations drawn with a fixed seed.
    std::vector<uint32_t> masks;
    const uint32_t all = (1u << effects.size()) - 1;
    if (effects.size() <= 8) {
        for (uint32_t m = 0; m <= all; ++m) masks.push_back(m);
    } else {
        masks = {0, all};
        for (size_t i = 0; i < effects.size(); ++i) masks.insert(masks.end(), {1u << i, all & ~(1u << i)});
        std::mt19937 rng(20261220);
        for (int i = 0; i < 128; ++i) masks.push_back(rng() & all);
    }
    for (uint32_t mask : masks) {
        for (size_t i = 0; i < effects.size(); ++i) r.postSettings().setEnabled(effects[i], mask & (1 << i));
        render::FrameResult f = r.render(req);
        size_t passes = f.timings.size();
        EXPECT_GE(passes, 4u) << "mask " << mask;
        long sum = 0;
        for (uint8_t v : f.ldr.u8) sum += v;
        EXPECT_GT(sum, 0) << "mask " << mask << " rendered black";
    }
}
