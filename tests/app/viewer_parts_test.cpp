// The viewer's parts that need no window: motion by real time (FrameClock), dynamic resolution
// holding a frame time, path times from the first keyframe, what F frames, the panel's size, and the settings panel itself drawn by Dear
// ImGui without a back end (labels fit; only the fields of the current variant are shown).
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "app/camera_control.h"
#include "app/dynamic_resolution.h"
#include "app/frame_clock.h"
#include "app/path_recorder.h"
#include "app/settings_ui.h"
#include "app/viewer_panel.h"
#include "app/viewer_script.h"
#include "asset/scene.h"
#include "post/bloom.h"
#include "post/chain.h"
#include "post/lens_flare.h"
#include "post/ssr.h"
#include "post/tonemap.h"
#include "support/gpu_fixture.h"  // TempDir, errorOf

using namespace afterglow;
using namespace afterglow::view;

TEST(FrameClock, MovesByRealTimeAtAnyRateButNotAcrossAStall) {
    for (double frame : {0.01, 0.5, 2.0}) {  // 100, 2 and 0.5 FPS, for 20 s each
        FrameClock c;
        double moved = 0.0;
        for (int i = 0; i < int(20.0 / frame); ++i) moved += c.tick(frame);
        EXPECT_NEAR(moved, 20.0, frame < 1.0 ? 1e-6 : 1.0 + 1e-6) << frame << " s frames (the first 2 s frame counts as 1 s)";
    }
    FrameClock c;
    for (int i = 0; i < 10; ++i) c.tick(0.5);
    EXPECT_DOUBLE_EQ(c.tick(30.0), 0.5) << "a 30 s stall moves like a normal frame";
}

TEST(FrameClock, HoldingWForTenSecondsAtTwoFpsMovesTenSecondsWorth) {
    // The defect: each frame's motion was capped at 0.25 s, so below 4 FPS the camera slowed.
    Camera cam;
    cam.position = {0, 0, 0};
    cam.target = {0, 0, 1};
    CameraControl control(cam);
    FrameClock clock;
    CameraInput in;
    in.forward = true;
    for (int i = 0; i < 20; ++i) control.update(in, float(clock.tick(0.5)));
    EXPECT_NEAR(glm::length(control.position()), 10.0f * control.speed, 1e-3f);
}

TEST(PathRecorder, TimesCountFromTheFirstKeyframe) {
    // The defect: after 12 minutes, K, move, K, K gave [0, 737.76, 749.09].
    PathRecorder r;
    Camera c;
    EXPECT_FLOAT_EQ(r.add(c, 726.43), 0.0f);
    EXPECT_NEAR(r.add(c, 737.76), 11.33f, 1e-4f);
    EXPECT_NEAR(r.add(c, 749.09), 22.66f, 1e-4f);
    EXPECT_NEAR(r.path.duration(), 22.66f, 1e-4f);
}

TEST(Framing, FrameLeavesOutTheFloor) {
    Scene demo = loadScene("demo");
    glm::vec3 lo, hi;
    framingBounds(demo, lo, hi);
    glm::vec3 all = demo.boundsMax() - demo.boundsMin(), objects = hi - lo;
    EXPECT_LT(objects.x, 0.8f * all.x) << "the demo's floor is wider than its objects";
    EXPECT_LT(objects.z, 0.8f * all.z);
    EXPECT_GT(objects.y, 0.9f * all.y) << "the objects keep their height";
}

TEST(PanelLayout, ScalesWithTheWindowAndDpi) {
    PanelLayout small = panelLayout({480, 270}, 1.0f), large = panelLayout({1920, 1080}, 1.0f), hidpi = panelLayout({960, 540}, 2.0f);
    EXPECT_LE(small.size.x, 0.42f * 480.0f) << "it was 360 px: 75% of a 480-wide window";
    EXPECT_GE(large.size.x, 400.0f);
    EXPECT_LE(large.size.x, 420.0f);
    EXPECT_FLOAT_EQ(hidpi.size.x, 2.0f * small.size.x) << "twice the pixels per point, twice the size";
    EXPECT_LE(panelLayout({150, 100}, 1.0f).size.x, 150.0f) << "never wider than the window";
}

namespace {

// Dear ImGui without a back end: a context, a built font atlas, and a window of the panel's size.
struct HeadlessUi {
    HeadlessUi() {
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        unsigned char* px;
        int w, h;
        io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);
    }
    ~HeadlessUi() { ImGui::DestroyContext(); }
    template <class F>
    void frame(glm::vec2 window, F&& body) {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = {window.x, window.y};
        io.DeltaTime = 1.0f / 60.0f;
        ImGui::NewFrame();
        PanelLayout l = panelLayout(window, 1.0f);
        ImGui::SetNextWindowPos({l.pos.x, l.pos.y});
        ImGui::SetNextWindowSize({l.size.x, l.size.y});
        ImGui::Begin("panel");
        body();
        ImGui::End();
        ImGui::EndFrame();
    }
};

// Collects the names of the fields a visit list shows in the panel.
struct ShownFields {
    std::vector<std::string> names;
    bool when(bool active) { return active; }
    template <class T, class... Rest>
    void field(const char* k, T&, Rest...) {
        names.push_back(k);
    }
    void choice(const char* k, int&, ChoiceNames) { names.push_back(k); }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
    bool has(const std::string& n) const { return std::find(names.begin(), names.end(), n) != names.end(); }
};

}  // namespace

TEST(SettingsPanel, EveryLabelFitsAtAnyPanelWidth) {
    // The defect: fxaa's edge_threshold and edge_threshold_min both read "edge_threshol".
    HeadlessUi ui;
    post::ChainSettings defaults, others;  // every variant's fields, between the two
    others.get<post::BloomSettings>().variant = post::BloomVariant::gaussian;
    others.get<post::LensFlareSettings>().variant = post::LensFlareVariant::screen;
    others.get<post::SsrSettings>().variant = post::SsrVariant::linear;
    others.get<post::TonemapSettings>().exposureMode = post::ExposureMode::automatic;
    others.get<post::TonemapSettings>().encoding = post::DisplayEncoding::gamma;
    for (post::ChainSettings* s : {&defaults, &others})
        for (glm::vec2 window : {glm::vec2(480, 270), glm::vec2(800, 450), glm::vec2(1280, 720), glm::vec2(1920, 1080)}) {
            std::vector<std::string> clipped;
            ui.frame(window, [&] {
                for (EffectSection& e : effectSections(*s, "")) {  // every registered effect
                    ImGui::SetNextItemOpen(true);
                    settingsUi(e.label.c_str(), *e.settings, &clipped);
                }
            });
            std::string names;
            for (auto& n : clipped) names += n + " ";
            EXPECT_TRUE(clipped.empty()) << "window " << window.x << "x" << window.y << ": clipped " << names;
        }
}

TEST(SettingsPanel, PassTimesStayInsideThePanel) {
    // They were "%-22s %8.3f ms" lines: in a 640-wide window the times ran past the panel's edge.
    HeadlessUi ui;
    FrameStats stats;
    for (const char* name : {"shadow", "gbuffer", "lens_flare.visibility", "bloom.composite", "ssr.trace"})
        stats.passes.push_back({name, 648.123, 0});
    stats.renderMs = 12345.678;
    for (glm::vec2 window : {glm::vec2(480, 270), glm::vec2(640, 360), glm::vec2(1920, 1080)}) {
        std::vector<std::string> clipped;
        ui.frame(window, [&] { passTimesUi(stats, &clipped); });
        EXPECT_TRUE(clipped.empty()) << "window " << window.x << ": " << clipped.size() << " rows past the edge";
    }
}

TEST(SettingsPanel, ShowsOnlyTheFieldsOfTheCurrentVariant) {
    post::BloomSettings bloom;
    bloom.variant = post::BloomVariant::gaussian;
    ShownFields g;
    bloom.visit(g);
    EXPECT_TRUE(g.has("iterations"));
    EXPECT_FALSE(g.has("knee"));
    EXPECT_FALSE(g.has("levels"));
    bloom.variant = post::BloomVariant::pyramid;
    ShownFields p;
    bloom.visit(p);
    EXPECT_TRUE(p.has("knee") && p.has("levels"));
    EXPECT_FALSE(p.has("iterations"));
    post::LensFlareSettings flare;  // sprites by default
    ShownFields f;
    flare.visit(f);
    EXPECT_TRUE(f.has("occlusion_bias"));
    EXPECT_FALSE(f.has("distortion"));
    post::TonemapSettings t;  // manual exposure, aces_fitted, srgb
    ShownFields tf;
    t.visit(tf);
    EXPECT_FALSE(tf.has("key") || tf.has("k") || tf.has("white") || tf.has("gamma"));
    // The scene file still reads and writes every field, whatever the variant.
    Json j = writeSettings(bloom);
    EXPECT_TRUE(j.contains("iterations") && j.contains("knee"));
}

// A frame that costs 20 ms plus 180 ms at full resolution (pixel-bound, so × scale²), with ±5%
// noise: the scale settles where the frame holds 100 ms and stays there.
TEST(DynamicResolution, SettlesWhereTheFrameHoldsItsTargetAndStays) {
    DynamicResolution d;
    d.targetMs = 100.0f;
    auto cost = [](float scale, int i) { return (20.0f + 180.0f * scale * scale) * (1.0f + 0.05f * float((i * 7919) % 21 - 10) / 10.0f); };
    int changes = 0, lastChange = 0;
    for (int i = 0; i < 200; ++i)
        if (d.update(cost(d.scale, i))) {
            ++changes;
            lastChange = i;
        }
    float settled = 20.0f + 180.0f * d.scale * d.scale;
    EXPECT_GE(settled, 85.0f) << "scale " << d.scale;
    EXPECT_LE(settled, 110.0f) << "scale " << d.scale;
    EXPECT_LE(changes, 4) << "it does not hunt";
    EXPECT_LT(lastChange, 50);
    // Lighter frames: back up to full resolution, never past it.
    for (int i = 0; i < 100; ++i) d.update(30.0f);
    EXPECT_EQ(d.scale, 1.0f);
    // Off: nothing moves.
    d.targetMs = 0.0f;
    EXPECT_FALSE(d.update(1000.0f));
}

TEST(ViewerScript, WaitReloadsTakesACountAndRejectsAnythingElse) {
    test::TempDir dir;
    const std::string path = (dir.path / "script.json").string();
    auto load = [&](const std::string& events) {
        std::ofstream(path) << "{\"events\": [" + events + "]}";
        return loadScript(path);
    };
    std::vector<ScriptEvent> ok = load(R"({"frame": 4, "wait_reloads": 3})");
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(ok[0].action, "wait_reloads");
    EXPECT_EQ(ok[0].value, 3.0f);
    for (const char* bad : {"0", "1.5", "\"1\"", "1001"})
        EXPECT_EQ(test::errorOf([&] { load(std::string(R"({"frame": 4, "wait_reloads": )") + bad + "}"); }),
                  path + ": events[0].wait_reloads: expected a count in [1, 1000]")
            << bad;
}
