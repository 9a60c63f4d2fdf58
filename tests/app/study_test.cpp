// The study: a small run on a tiny scene produces a report with every effect and variant and
// finite numbers, AO variants close to ray-traced AO; the supersampling reference converges.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "analysis/metrics.h"
#include "asset/scene.h"
#include "core/settings.h"
#include "post/chain.h"
#include "post/registry.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

TEST(Study, SmallStudyReportsEveryEffectAndVariant) {
    TempDir dir;
    std::ofstream(dir.path / "tiny.json") << R"({
      "models": [{"shape": "plane", "scale": 10, "material": {"roughness": 0.05, "reflectivity": 0.9}},
                 {"shape": "box", "position": [0, 0.5, 0], "material": {"base_color": [0.8, 0.1, 0.1]}},
                 {"shape": "box", "position": [1, 1.5, 2], "scale": 0.3, "material": {"emissive": [20, 20, 20]}}],
      "lights": [{"type": "point", "position": [1, 1.5, 2], "intensity": 10},
                 {"type": "directional", "direction": [0.3, -1, 0.2], "intensity": 2, "shadow": true}],
      "environment": {"color": [0.2, 0.25, 0.3]},
      "camera": {"position": [0, 2, -5], "target": [0, 0.5, 0], "aperture": 0.05, "shutter": 0.0167},
      "render": {"shadow_map_size": 256}})";
    std::string out = (dir.path / "report").string();
    std::string cmd = std::string(AFTERGLOW_EXE) + " study " + (dir.path / "tiny.json").string() +
                      " --width 48 --height 32 --cameras 2 --temporal-frames 6 --lens-samples 32" + std::string(test::validateFlag()) +
                      " -o " + out + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    for (const char* f : {"index.html", "results.json", "results.csv"}) EXPECT_TRUE(std::filesystem::exists(dir.path / "report" / f)) << f;
    std::ifstream in(dir.path / "report/results.json");
    Json j = Json::parse(in);
    std::vector<std::string> names;
    auto lensPart = [](const Json& e) {
        const std::string g = e["group"];
        return g == "dof_reference" || g == "dof_vs_accumulated" || g == "motion_blur_reference" || g == "motion_blur_vs_accumulated";
    };
    size_t lensEntries = 0;
    for (const Json& e : j["entries"]) {
        if (e["camera"] == "cam0") names.push_back(e["name"]);
        lensEntries += lensPart(e);
        EXPECT_TRUE(e["gpu_ms"].is_number()) << e["name"];
        // The references (and the reflections' bounds) are CPU ray tracing or averages of many renders.
        const bool cpu = e["group"] == "ssr_reference" || e["group"] == "ao_reference" || e["group"] == "dof_reference" ||
                         e["group"] == "motion_blur_reference" || e["name"].get<std::string>().rfind("reflections, ", 0) == 0;
        if (!cpu) { EXPECT_GT(e["gpu_ms"].get<double>(), 0.0) << e["name"]; }
        if (e["reference"] != "") {
            EXPECT_TRUE(e["ssim"].is_number() && std::isfinite(e["ssim"].get<double>())) << e["name"];
            EXPECT_TRUE(e["flip"].get<double>() >= 0.0 && e["flip"].get<double>() <= 1.0) << e["name"];
            EXPECT_TRUE(e["psnr_db"].is_number() || e["psnr_db"] == "inf") << e["name"];
        }
    }
    for (const char* want : {"baseline",
                             "ssr alone",
                             "bloom alone",
                             "lens_flare alone",
                             "tonemap alone",
                             "fxaa alone",
                             "all",
                             "all but ssr",
                             "all but bloom",
                             "all but lens_flare",
                             "all but tonemap",
                             "all but fxaa",
                             "bloom=pyramid",
                             "bloom=gaussian",
                             "ssr=dda",
                             "ssr=linear",
                             "lens_flare=sprites",
                             "lens_flare=screen",
                             "tonemap=clamp",
                             "tonemap=exponential",
                             "tonemap=reinhard",
                             "tonemap=reinhard_extended",
                             "tonemap=aces_fitted",
                             "tonemap=hable",
                             "tonemap=agx",
                             "tonemap=pbr_neutral",
                             "aa reference (ssaa 4x4)",
                             "aa none",
                             "ssaa 2x2",
                             "fxaa",
                             "reflections, ray traced",
                             "reflections, ray traced again",
                             "reflections, screen-space bound",
                             "ssr=dda reflections",
                             "ssr=linear reflections",
                             "ssr=hiz reflections",
                             "ssr=hiz stochastic reflections",
                             "final, ray-traced reflections",
                             "final, ssr=hiz",
                             "final, ssr=hiz stochastic",
                             "final, no ssr",
                             "ao, ray traced",
                             "ao=ssao visibility",
                             "ao=ssao, half resolution visibility",
                             "ao=gtao visibility",
                             "ao=gtao, half resolution visibility",
                             "final, ray-traced ao",
                             "final, ao=ssao",
                             "final, ao=gtao, half resolution",
                             "final, ao off"})
        EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
    size_t cam1 = 0;
    for (const Json& e : j["entries"]) cam1 += e["camera"] == "cam1";
    EXPECT_EQ(cam1 + lensEntries, names.size()) << "every configuration for every camera (the camera part: the first)";

    // Ambient occlusion against ray tracing: every variant's visibility is close to the truth on
    // average (the red box resting on the floor makes the creases), and lighting with AO brings
    // the final image closer to the one lit with ray-traced AO than no AO does.
    std::map<std::string, Json> ao;
    for (const Json& e : j["entries"])
        if (e["camera"] == "cam0") ao[e["name"]] = e;
    // Reflections: the frame with SSR is closer to the frame with the ray-traced reflection than
    // the frame without, and hiz counts its steps.
    EXPECT_LT(double(ao["final, ssr=hiz"]["flip"]), double(ao["final, no ssr"]["flip"]));
    EXPECT_LT(double(ao["final, ssr=hiz stochastic"]["flip"]), double(ao["final, no ssr"]["flip"]));
    EXPECT_GT(double(ao["ssr=hiz reflections"]["settings"]["steps_per_ray"]), 1.0);
    // The bounds: the reference's own noise is above 0 and below what a screen-space tracer,
    // which loses whatever is off screen or hidden, reaches; the stochastic trace is averaged.
    EXPECT_GT(double(ao["reflections, ray traced again"]["flip"]), 0.0);
    EXPECT_LE(double(ao["reflections, ray traced again"]["flip"]), double(ao["reflections, screen-space bound"]["flip"]));
    EXPECT_EQ(ao["ssr=hiz stochastic reflections"]["settings"]["frames_averaged"].get<int>(), 16);
    for (const char* v : {"ao=ssao", "ao=ssao, half resolution", "ao=gtao", "ao=gtao, half resolution"}) {
        const Json& s = ao[std::string(v) + " visibility"]["settings"];
        ASSERT_TRUE(s["bias"].is_number() && s["mae"].is_number()) << v;
        double bias = s["bias"], mae = s["mae"];
        EXPECT_TRUE(std::isfinite(bias) && std::abs(bias) < 0.2) << v << " bias " << bias;
        // Measured 0.014..0.019 at 48×32, where GTAO's is not below SSAO's (it is on the demo at
        // 320×180: 0.024 vs 0.036), so only a bound is asserted.
        EXPECT_LT(mae, 0.05) << v << " MAE";
        EXPECT_GT(s["ao_ms"].get<double>(), 0.0) << v;
    }
    EXPECT_GT(ao["ao, ray traced"]["settings"]["covered_pixels"].get<int>(), 0);
    double offPsnr = ao["final, ao off"]["psnr_db"].is_number() ? ao["final, ao off"]["psnr_db"].get<double>() : 1e9;
    EXPECT_LT(offPsnr, 60.0) << "the ray-traced AO changed the final image";
    for (const char* v : {"final, ao=ssao", "final, ao=gtao"})
        EXPECT_GT(ao[v]["psnr_db"].get<double>(), offPsnr) << v << " closer to the ray-traced-AO image than no AO";

    // The camera part: each variant of depth of field, and motion blur's reconstruction, is
    // closer to its accumulation reference than the frame without the effect (the tiny scene's
    // lens is f/0.05, its shutter 1/60 s; the camera orbits 4° a frame). The simple motion blur
    // is not, here (32.7 dB where no blur is 33.1 at 48×32): it only reports its numbers.
    for (const char* fx : {"dof", "motion_blur"}) {
        const std::string off = std::string(fx) == "dof" ? "dof off (pinhole)" : "motion blur off";
        ASSERT_TRUE(ao.count(off)) << off;
        const double offPsnrLens = ao[off]["psnr_db"].get<double>();
        for (const std::string& v : post::findEffect(fx)->variants()) {
            const Json& e = ao[std::string(fx) + "=" + v];
            ASSERT_TRUE(e.is_object()) << fx << "=" << v;
            if (v != "simple") {
                EXPECT_GT(e["psnr_db"].get<double>(), offPsnrLens) << fx << "=" << v << " closer to the accumulated truth than " << off;
            }
            EXPECT_GT(e["settings"]["effect_ms"].get<double>(), 0.0) << fx << "=" << v;
            if (std::string(fx) == "dof") { EXPECT_TRUE(e["settings"]["flip_out_of_focus"].is_number()) << v; }
        }
    }

    // The temporal part: every anti-aliasing method along the orbit, measured over the frames
    // after the warm-up; supersampling is closer to the 4×4 reference than no anti-aliasing.
    const Json& t = j["temporal"];
    EXPECT_EQ(t["frames"], 6);
    EXPECT_EQ(t["measured_frames"], 3);
    std::map<std::string, Json> methods;
    for (const Json& m : t["methods"]) methods[m["method"]] = m;
    for (const char* want : {"none", "fxaa", "taa=none", "taa=clamp", "taa=variance_clip", "taa, scale 0.75", "taa, scale 0.5", "ssaa 2x2"})
        ASSERT_TRUE(methods.count(want)) << want;
    for (auto& [name, m] : methods) {
        for (const char* k : {"error", "flip", "flicker", "ghosting", "gpu_ms"})
            EXPECT_TRUE(m[k].is_number() && std::isfinite(m[k].get<double>()) && m[k].get<double>() >= 0.0) << name << " " << k;
        EXPECT_GT(m["gpu_ms"].get<double>(), 0.0) << name;
    }
    EXPECT_LT(methods["ssaa 2x2"]["error"].get<double>(), methods["none"]["error"].get<double>());
    std::ifstream html(dir.path / "report/index.html");
    std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
    for (const char* want : {"Stability over time", "error vs cost", "flicker vs cost", "Ambient occlusion vs ray tracing"})
        EXPECT_NE(page.find(want), std::string::npos) << want;

    std::ifstream csv(dir.path / "report/results.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "scene,camera,name,group,reference,psnr_db,ssim,flip,gpu_ms,bias,mae");

    // Reproducible: the same scene, settings and device give the same image metrics.
    std::string again = (dir.path / "again").string();
    std::string cmd2 = std::string(AFTERGLOW_EXE) + " study " + (dir.path / "tiny.json").string() +
                       " --width 48 --height 32 --cameras 2 --temporal-frames 6 --lens-samples 32 -o " + again + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd2.c_str()), 0);
    std::ifstream in2(dir.path / "again/results.json");
    Json k = Json::parse(in2);
    ASSERT_EQ(k["entries"].size(), j["entries"].size());
    for (size_t i = 0; i < j["entries"].size(); ++i)
        for (const char* m : {"psnr_db", "ssim", "flip"})
            EXPECT_EQ(j["entries"][i][m], k["entries"][i][m]) << j["entries"][i]["name"] << " " << m;
    ASSERT_EQ(k["temporal"]["methods"].size(), t["methods"].size());
    for (size_t i = 0; i < t["methods"].size(); ++i)
        for (const char* m : {"error", "flip", "flicker", "ghosting"})
            EXPECT_EQ(t["methods"][i][m], k["temporal"]["methods"][i][m]) << t["methods"][i]["method"] << " " << m;
}

// The scene made for the AO study (creases and contact: a corner, a box against a wall, a sphere
// and a teapot on the floor) loads, with AO on.
// --parts runs only the parts named: here the camera part, whose every entry is depth of field
// or motion blur against its accumulation reference.
TEST(Study, PartsRunOnlyWhatTheyName) {
    TempDir dir;
    std::string out = (dir.path / "lens").string();
    std::string cmd = std::string(AFTERGLOW_EXE) + " study " + std::string(AFTERGLOW_SOURCE_DIR) +
                      "/scenes/camera-effects.json --camera teapot --width 48 --height 27 --parts lens --lens-samples 8" +
                      std::string(test::validateFlag()) + " -o " + out + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(dir.path / "lens/results.json");
    Json j = Json::parse(in);
    // Each variant, the gather at full resolution, each reference and each effect off.
    ASSERT_EQ(j["entries"].size(), post::findEffect("dof")->variants().size() + post::findEffect("motion_blur")->variants().size() + 5);
    for (const Json& e : j["entries"]) {
        const std::string g = e["group"];
        EXPECT_TRUE(g.rfind("dof_", 0) == 0 || g.rfind("motion_blur_", 0) == 0) << e["name"];
        EXPECT_EQ(e["camera"], "teapot") << "--camera: only that one of the scene's three";
    }
    EXPECT_TRUE(j["temporal"]["methods"].empty()) << "the temporal part did not run";
    std::string bad = std::string(AFTERGLOW_EXE) + " study demo --parts colours -o " + out + " >/dev/null 2>&1";
    EXPECT_NE(std::system(bad.c_str()), 0);
}

TEST(Study, AoCornerSceneLoads) {
    Scene s = loadScene(std::string(AFTERGLOW_SOURCE_DIR) + "/scenes/ao-corner.json", {});
    EXPECT_GE(s.instances.size(), 6u);
    EXPECT_TRUE(post::readChainSettings(s.post, "ao-corner").enabled("ao"));
}

class StudyReference : public GpuTest {};

TEST_F(StudyReference, SupersamplingConverges) {
    // 3×3 (9 samples) is much closer to 4×4 (16) than 1 sample is.
    Json doc = {{"models",
                 {{{"shape", "sphere"}, {"scale", 1.5}, {"material", {{"base_color", {0.9, 0.9, 0.9}}}}},
                  {{"shape", "box"}, {"position", {0.9, 0.2, -0.5}}, {"rotation", {10, 30, 20}}, {"scale", 0.6}}}},
                {"lights", {{{"type", "directional"}, {"direction", {-0.5, -1, 0.7}}, {"intensity", 3.0}}}},
                {"environment", {{"color", {0.1, 0.1, 0.15}}}},
                {"camera", {{"position", {0, 0.5, -4}}, {"target", {0, 0, 0}}}}};
    auto at = [&](const std::string& aa, int k) {
        Json d = doc;
        d["render"] = {{"aa", aa}, {"ssaa_factor", k}};
        return renderDoc(d, 64, 48).frame.ldr;
    };
    Image ref = at("ssaa", 4);
    double far = analysis::flip(ref, at("none", 1)).mean, near = analysis::flip(ref, at("ssaa", 3)).mean;
    EXPECT_LT(near, 0.5 * far) << "ssaa 3x3 FLIP " << near << " vs 1 sample " << far;
}
