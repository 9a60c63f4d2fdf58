// The viewer under Xvfb on lavapipe with the validation layer: scripted sessions exit 0, the
// screenshot matches `afterglow render` of the same camera, toggling an effect or moving the camera
// changes the next one, and resizing / minimising keep it running without validation messages.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "analysis/metrics.h"
#include "core/file.h"
#include "core/sanitizer.h"
#include "gpu/shader.h"
#include "support/gpu_fixture.h"  // TempDir, floorRises
#include "support/light_demo.h"

using namespace afterglow;
namespace fs = std::filesystem;

namespace {

int runViewer(const fs::path& dir, const std::string& script, const std::string& extra = "",
              const std::string& size = "--width 160 --height 96", const std::string& scene = "demo") {
    std::ofstream(dir / "script.json") << script;
    std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(AFTERGLOW_EXE) + " view " + scene + " " + size +
                      test::validateFlag() + " --script " + (dir / "script.json").string() + " " + extra + " > " +
                      (dir / "viewer.log").string() + " 2>&1";
    int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string log(const fs::path& dir) {
    std::ifstream in(dir / "viewer.log");
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(Viewer, ScreenshotMatchesHeadlessRenderAndChangesWithEffectsAndCamera) {
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 2, "screenshot": ")" +
                                      d + R"(a.png"},
        {"frame": 3, "toggle": "bloom"},
        {"frame": 4, "screenshot": ")" +
                                      d + R"(b.png"},
        {"frame": 5, "toggle": "bloom"},
        {"frame": 5, "key": "w", "down": true},
        {"frame": 30, "key": "w", "down": false},
        {"frame": 31, "screenshot": ")" +
                                      d + R"(c.png"},
        {"frame": 32, "print_camera": true},
        {"frame": 33, "quit": true}]})"),
              0)
        << log(dir.path);
    std::string cmd = std::string(AFTERGLOW_EXE) + " render demo --width 160 --height 96 -o " + d + "ref.png";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    Image a = loadImage(d + "a.png"), b = loadImage(d + "b.png"), c = loadImage(d + "c.png"), ref = loadImage(d + "ref.png");
    EXPECT_GT(analysis::psnr(a, ref), 40.0) << "the viewer is the same renderer";
    double toggled = analysis::psnr(a, b);
    EXPECT_LT(toggled, 45.0) << "bloom off changes the image";
    EXPECT_LT(analysis::psnr(a, c), 30.0) << "moving forward changes the view";
    EXPECT_NE(log(dir.path).find("\"camera\""), std::string::npos) << "print_camera writes scene-file JSON";
}

// Click to focus (the script's "focus" event is the click): with depth of field on, focusing on
// the near floor changes the image, and focusing back on the teapot (at the camera's focus
// distance, its target's) gives the first image back.
TEST(Viewer, ClickToFocusMovesTheFocus) {
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 1, "set": "post.dof.enabled=true"},
        {"frame": 3, "screenshot": ")" +
                                      d + R"(teapot.png"},
        {"frame": 4, "focus": [0.5, 0.97]},
        {"frame": 6, "screenshot": ")" +
                                      d + R"(floor.png"},
        {"frame": 7, "focus": [0.5, 0.5]},
        {"frame": 9, "screenshot": ")" +
                                      d + R"(back.png"},
        {"frame": 10, "quit": true}]})"),
              0)
        << log(dir.path);
    Image teapot = loadImage(d + "teapot.png"), floor = loadImage(d + "floor.png"), back = loadImage(d + "back.png");
    // Measured 26.2 dB (another focus) and 35.7 dB (the teapot's surface, against the target's distance).
    EXPECT_LT(analysis::psnr(teapot, floor), 30.0) << "focused on the floor, the image changes";
    EXPECT_GT(analysis::psnr(teapot, back), 32.0) << "focused back on the teapot, it is as before";
}

TEST(Viewer, SurvivesResizeAndMinimise) {
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    EXPECT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 2, "resize": [200, 120]},
        {"frame": 4, "resize": [96, 64]},
        {"frame": 6, "minimize": true},
        {"frame": 9, "restore": true},
        {"frame": 10, "resize": [180, 100]},
        {"frame": 12, "split": true},
        {"frame": 14, "window_screenshot": ")" +
                                      d + R"(w.png"},
        {"frame": 15, "set": "render.aa=ssaa"},
        {"frame": 17, "screenshot": ")" +
                                      d + R"(s.png"},
        {"frame": 18, "quit": true}]})"),
              0)
        << log(dir.path);
    Image w = loadImage(d + "w.png"), s = loadImage(d + "s.png");
    EXPECT_GT(w.width, 0);
    EXPECT_EQ(s.width, w.width) << "the frame follows the window size";
}

TEST(Viewer, ThreeHundredResizesLeaveMemoryFlat) {
    // 300 resizes (60 under ASan), one a frame, through 10 window sizes. At three checkpoints (after 100, 200 and
    // 300 resizes) the window goes back to 96x64 and memory is sampled over 8 frames. What
    // afterglow owns is judged, never the process heap, which the driver shares (lavapipe's JIT and
    // threads move it by tens of MiB, more on a loaded machine: that made this test flaky):
    //  - live GPU objects of the wrappers and device memory: the same at all three checkpoints;
    //  - the heap afterglow's own code holds (core/memory.h): its floor at each checkpoint (the least
    //    of 8 samples) may rise once (a container reaching its working size) but not in both
    //    intervals by 16 KiB, as a leak of 164 bytes a resize would make it. On dev it rises by
    //    about 0.5 KiB per interval (the frame-time history filling up to its 240 entries).
    test::TempDir dir;
    std::string mem = (dir.path / "memory.json").string();
    std::string events;
    auto add = [&](int frame, const std::string& what) { events += fmt::format("{{\"frame\": {}, {}}},\n", frame, what); };
    int frame = 1, resizes = 0;
    auto resizeFor = [&](int count) {
        for (int i = 0; i < count; ++i, ++resizes)
            add(frame++, fmt::format("\"resize\": [{}, {}]", 64 + 8 * (resizes % 10), 40 + 6 * (resizes % 7)));
    };
    auto checkpoint = [&] {
        add(frame, "\"resize\": [96, 64]");
        frame += 4;
        for (int i = 0; i < 8; ++i) add(frame++, "\"memory\": \"" + mem + "\"");
    };
    // Under ASan the heap is not counted (LeakSanitizer judges leaks at exit): 20 resizes per
    // interval are enough for the GPU-object and device-memory checks.
    const int perInterval = AFTERGLOW_ASAN ? 20 : 100;
    for (int c = 0; c < 3; ++c) {
        resizeFor(perInterval);
        checkpoint();
    }
    add(frame, "\"quit\": true");
    events.resize(events.size() - 2);  // the last ",\n"
    // The light demo: the frame's graph and every resource it resizes, without the demo's models.
    ASSERT_EQ(runViewer(dir.path, "{\"events\": [\n" + events + "]}", "--set render.aa=none", "--width 160 --height 96",
                        test::writeLightDemo(dir.path)),
              0)
        << log(dir.path);
    std::ifstream in(mem);
    Json samples = Json::parse(in);
    ASSERT_EQ(samples.size(), 24u);
    for (size_t k : {15u, 23u}) {
        EXPECT_EQ(samples[k]["device_bytes"], samples[7]["device_bytes"]) << "device memory grew by sample " << k;
        EXPECT_EQ(samples[k]["gpu_objects"], samples[7]["gpu_objects"]) << "GPU objects leaked by sample " << k;
    }
    EXPECT_GT(samples[7]["gpu_objects"].get<int>(), 10) << "the wrappers count what they create";
    if (samples[0]["owned_heap_counted"].get<bool>()) {
        std::vector<double> owned;
        for (const Json& m : samples) owned.push_back(m["owned_heap_bytes"].get<double>());
        std::vector<double> rises = test::floorRises(owned, {0, 8, 16, 24});
        RecordProperty("owned_heap_floor_rises_bytes", fmt::format("{} {}", rises[0], rises[1]));
        EXPECT_LT(std::min(rises[0], rises[1]), 16.0 * 1024.0)
            << "afterglow's heap floor rose by " << rises[0] / 1024.0 << " KiB and then by " << rises[1] / 1024.0 << " KiB per 100 resizes";
        EXPECT_GT(owned[0], 100e3) << "the count sees afterglow's allocations";
    }
    EXPECT_EQ(resizes, 3 * perInterval);
    EXPECT_NE(log(dir.path).find(fmt::format("; {} swapchain rebuilds", resizes + 3)), std::string::npos)
        << "every resize rebuilt the swapchain: " << log(dir.path);
}

TEST(Viewer, BadScriptIsOneLineError) {
    test::TempDir dir;
    EXPECT_NE(runViewer(dir.path, R"({"events": [{"frame": 1, "jump": true}]})"), 0);
    EXPECT_NE(log(dir.path).find("events[0]"), std::string::npos) << log(dir.path);
}

TEST(Viewer, SuccessfulShaderReloadsKeepRendering) {
    // Every successful reload used to crash (double free in Pipeline's move assignment).
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path,
                        R"({"events": [
        {"frame": 2, "screenshot": ")" +
                            d + R"(a.png"},
        {"frame": 3, "reload_shaders": true},
        {"frame": 5, "reload_shaders": true},
        {"frame": 7, "screenshot": ")" +
                            d + R"(b.png"},
        {"frame": 8, "quit": true}]})",
                        "--set render.aa=none"),
              0)
        << log(dir.path);
    EXPECT_NE(log(dir.path).find("shaders reloaded"), std::string::npos) << log(dir.path);
    EXPECT_GT(analysis::psnr(loadImage(d + "a.png"), loadImage(d + "b.png")), 40.0) << "the same shaders, the same image";
}

TEST(Viewer, HotReloadEditBreakAndFixEachApply) {
    // Edit the tone mapper (the image darkens), break it (the last good pipeline stays), fix it
    // (the original applies again), each step once the viewer has printed the line before it.
    // The script holds its frame (wait_reloads) until the watcher has tried the reload each step
    // makes, so the order is the same however long a frame or a compile takes on a loaded machine.
    // The light demo: the frame's machinery with the tone mapper, at a few ms a frame.
    test::TempDir dir;
    fs::path shaders = dir.path / "shaders";
    fs::copy(gpu::ShaderCompiler::defaultRoot(), shaders, fs::copy_options::recursive);
    const fs::path tonemap = shaders / "post/tonemap.hlsl";
    const std::string original = readTextFile(tonemap), store = "ldr[id.xy] = float4(c, 1.0);";
    ASSERT_NE(original.find(store), std::string::npos);
    std::string dark = original;
    dark.replace(dark.find(store), store.size(), "ldr[id.xy] = float4(c * 0.5, 1.0);");
    std::string d = dir.path.string() + "/";
    std::ofstream(dir.path / "script.json") << R"({"events": [
        {"frame": 2, "screenshot": ")" + d + R"(a.png"},
        {"frame": 3, "wait_reloads": 1},
        {"frame": 5, "screenshot": ")" + d + R"(b.png"},
        {"frame": 6, "wait_reloads": 2},
        {"frame": 8, "wait_reloads": 3},
        {"frame": 10, "screenshot": ")" + d + R"(c.png"},
        {"frame": 11, "quit": true}]})";
    // The shader cache is keyed by the preprocessed source: the copied shaders hit the shared
    // cache (a cold one costs a minute under ASan), and each edit is compiled anew.
    std::string cmd = "AFTERGLOW_SHADERS=" + shaders.string() + " xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(AFTERGLOW_EXE) +
                      " view " + test::writeLightDemo(dir.path) + " --width 96 --height 64" + test::validateFlag() +
                      " --set render.aa=none --script " + (dir.path / "script.json").string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    // Each step: the line to wait for, and the source to write when it comes.
    const std::vector<std::pair<std::string, std::string>> steps = {{"screenshot " + d + "a.png", dark},
                                                                    {"screenshot " + d + "b.png", "this is not HLSL;\n"},
                                                                    {"shader reload failed: post/tonemap.hlsl", original}};
    // Saved as editors save: a new file renamed over the old one. Written in place, the watcher
    // could see the truncated file and then the finished one, and reload twice for one edit
    // (seen under ASan on a loaded machine).
    auto save = [&](const std::string& text) {
        fs::path tmp = tonemap;
        tmp += ".new";
        std::ofstream(tmp, std::ios::trunc) << text;
        fs::rename(tmp, tonemap);
    };
    std::string out;
    char line[4096];
    size_t step = 0;
    while (std::fgets(line, sizeof(line), p)) {
        out += line;
        if (step < steps.size() && std::string(line).find(steps[step].first) != std::string::npos) save(steps[step++].second);
    }
    int rc = pclose(p);
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << out;
    EXPECT_EQ(step, steps.size()) << out;
    // In order: the edit reloaded before b; the break failed after b; the fix reloaded before c.
    size_t shotB = out.find("screenshot " + d + "b.png"), shotC = out.find("screenshot " + d + "c.png");
    size_t failed = out.find("shader reload failed: post/tonemap.hlsl");
    EXPECT_LT(out.find("shaders reloaded"), shotB) << "the edit applied before b: " << out;
    ASSERT_NE(failed, std::string::npos) << out;
    EXPECT_GT(failed, shotB) << out;
    EXPECT_LT(out.find("shaders reloaded", failed), shotC) << "the fix applied before c: " << out;
    Image a = loadImage(d + "a.png"), b = loadImage(d + "b.png"), c = loadImage(d + "c.png");
    double meanA = 0, meanB = 0;
    for (size_t i = 0; i < a.u8.size(); i += 4) meanA += a.u8[i + 1], meanB += b.u8[i + 1];
    EXPECT_LT(meanB, 0.6 * meanA) << "the darkening edit applied: " << out;
    EXPECT_GT(analysis::psnr(a, c), 40.0) << "the fix brought the original back";
}

TEST(Viewer, RecordsACameraPathThatRenderReplaysToFrames) {
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 1, "add_keyframe": true},
        {"frame": 1, "key": "w", "down": true},
        {"frame": 31, "key": "w", "down": false},
        {"frame": 31, "add_keyframe": true},
        {"frame": 32, "save_path": ")" +
                                      d + R"(path.json"},
        {"frame": 33, "quit": true}]})"),
              0)
        << log(dir.path);
    std::ifstream in(dir.path / "path.json");
    Json p = Json::parse(in);
    ASSERT_EQ(p["keyframes"].size(), 2u);
    EXPECT_NE(p["keyframes"][0]["position"], p["keyframes"][1]["position"]) << "the camera moved between keyframes";
    EXPECT_NEAR(p["keyframes"][1]["time"].get<double>(), 0.5, 0.05) << "30 frames at 1/60 s";
    std::string cmd = std::string(AFTERGLOW_EXE) + " render demo --width 64 --height 36" + test::validateFlag() + " --camera-path " + d +
                      "path.json --frames-dir " + d + "frames > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    int frames = 0;
    for (auto& e : fs::directory_iterator(dir.path / "frames")) frames += e.path().extension() == ".png";
    EXPECT_EQ(frames, 16) << "0.5 s at 30 fps, both ends";
    Image first = loadImage(d + "frames/frame_00000.png"), last = loadImage(d + "frames/frame_00015.png");
    EXPECT_LT(analysis::psnr(first, last), 35.0) << "the path moves";
}

TEST(Viewer, PathTimesCountFromTheFirstKeyframe) {
    // The first key comes half a second in: its time is 0, the next one's 0.5 (it was 1.0).
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 30, "add_keyframe": true},
        {"frame": 30, "key": "d", "down": true},
        {"frame": 60, "add_keyframe": true},
        {"frame": 61, "save_path": ")" +
                                      d + R"(path.json"},
        {"frame": 62, "quit": true}]})"),
              0)
        << log(dir.path);
    std::ifstream in(dir.path / "path.json");
    Json p = Json::parse(in);
    ASSERT_EQ(p["keyframes"].size(), 2u);
    EXPECT_FLOAT_EQ(p["keyframes"][0]["time"].get<float>(), 0.0f);
    EXPECT_NEAR(p["keyframes"][1]["time"].get<double>(), 0.5, 1e-3);
}

TEST(Viewer, PerPassTimingsAreSerialOnCpuDevicesAndAddUp) {
    // On lavapipe, GPU timestamps put every post pass at 0.01-0.05 ms (ssr.trace 0.03 ms of a
    // 200 ms frame); timed serially, as render and bench do, ssr.trace is about 4% of the frame.
    test::TempDir dir;
    ASSERT_EQ(runViewer(dir.path, R"({"events": [{"frame": 4, "print_timings": true}, {"frame": 5, "quit": true}]})"), 0) << log(dir.path);
    std::string out = log(dir.path);
    size_t at = out.find("{\"timings\"");
    ASSERT_NE(at, std::string::npos) << out;
    Json t = Json::parse(out.substr(at, out.find('\n', at) - at))["timings"];
    EXPECT_EQ(t["mode"], "serial");
    double total = t["total_ms"].get<double>(), render = t["render_ms"].get<double>();
    EXPECT_GT(total, 0.5 * render) << "the passes make up the render call";
    EXPECT_LE(total, render * 1.001);
    EXPECT_GT(t["passes"]["ssr.trace"].get<double>(), 0.005 * total) << t.dump();
}

TEST(Viewer, SplitStartsAsACopyOfAWithADividerLine) {
    // A's tone mapping off, then split: B must match A (it started from defaults), and a light
    // line marks the boundary. 480x270: the panel stays left of the divider at x = 240.
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path,
                        R"({"events": [
        {"frame": 2, "toggle": "tonemap"},
        {"frame": 3, "split": true},
        {"frame": 5, "screenshot": ")" +
                            d + R"(a.png"},
        {"frame": 5, "window_screenshot": ")" +
                            d + R"(w.png"},
        {"frame": 6, "quit": true}]})",
                        "--set render.aa=none", "--width 480 --height 270"),
              0)
        << log(dir.path);
    Image a = loadImage(d + "a.png"), w = loadImage(d + "w.png");
    ASSERT_EQ(a.width, w.width);
    ASSERT_EQ(a.height, w.height);
    auto crop = [](const Image& img, int x0, int x1) {
        Image c;
        c.width = x1 - x0;
        c.height = img.height;
        for (int y = 0; y < img.height; ++y)
            c.u8.insert(c.u8.end(), img.u8.begin() + (size_t(y) * img.width + x0) * 4, img.u8.begin() + (size_t(y) * img.width + x1) * 4);
        return c;
    };
    int cut = w.width / 2;
    EXPECT_GT(analysis::psnr(crop(w, cut + 4, w.width), crop(a, cut + 4, a.width)), 40.0) << "B shows A's settings";
    auto columnMean = [](const Image& img, int x) {
        double sum = 0;
        for (int y = 0; y < img.height; ++y)
            for (int c = 0; c < 3; ++c) sum += img.u8[(size_t(y) * img.width + x) * 4 + c];
        return sum / (3.0 * img.height);
    };
    double line = 0, frame = 0;
    for (int x = cut - 2; x <= cut + 1; ++x) line = std::max(line, columnMean(w, x)), frame = std::max(frame, columnMean(a, x));
    EXPECT_GT(line, 200.0) << "a light divider line";
    EXPECT_LT(frame, 200.0) << "the frame itself has no light column there";
}

TEST(Viewer, DebugViewShowsGraphResources) {
    test::TempDir dir;
    std::string d = dir.path.string() + "/";
    ASSERT_EQ(runViewer(dir.path, R"({"events": [
        {"frame": 2, "screenshot": ")" +
                                      d + R"(image.png"},
        {"frame": 3, "debug_view": "lighting.normal"},
        {"frame": 4, "screenshot": ")" +
                                      d + R"(normal.png"},
        {"frame": 5, "debug_view": "bloom.down2"},
        {"frame": 6, "screenshot": ")" +
                                      d + R"(bloom.png"},
        {"frame": 7, "quit": true}]})"),
              0)
        << log(dir.path);
    Image image = loadImage(d + "image.png"), normal = loadImage(d + "normal.png"), bloom = loadImage(d + "bloom.png");
    EXPECT_LT(analysis::psnr(image, normal), 20.0);
    EXPECT_LT(analysis::psnr(normal, bloom), 20.0);
    // The floor faces up: its view-space normal has a large +y, so green dominates there.
    const uint8_t* floor = &normal.u8[(size_t(90) * normal.width + 80) * 4];
    EXPECT_GT(int(floor[1]), int(floor[0]));
    // A missing resource from the command line: one clear line.
    std::string cmd = std::string(AFTERGLOW_EXE) + " render demo --width 32 --height 18 --debug-view nope -o " + d + "x.png 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    char buf[512] = {0};
    size_t n = fread(buf, 1, sizeof(buf) - 1, p);
    pclose(p);
    EXPECT_EQ(std::string(buf, n).rfind("error: debug view: no resource named 'nope'", 0), 0u) << buf;
    EXPECT_FALSE(fs::exists(d + "x.png"));
}
