// Bad input at the command line: one-line error naming the file and the problem, non-zero exit,
// no output file written.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "asset/image.h"
#include "core/file.h"
#include "core/settings.h"
#include "support/gpu_fixture.h"  // TempDir

namespace fs = std::filesystem;

namespace {

struct Result {
    int code;
    std::string err;
};

// Runs the executable with `args`, keeping stderr only.
Result run(const std::string& args, const std::string& env = "") {
    std::string cmd = env + std::string(AFTERGLOW_EXE) + " " + args + " 2>&1 1>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

void expectCleanFailure(const Result& r, const std::string& prefix, const fs::path& output) {
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(r.err.rfind("error: " + prefix, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(output)) << "nothing half-written";
    for (auto& e : fs::directory_iterator(output.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary left: " << e.path();
}

}  // namespace

TEST(Cli, AnUnknownPresetFailsCleanly) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png";
    Result r = run("render demo --width 32 --height 18 --preset max -o " + out.string());
    expectCleanFailure(r, "--preset: no preset 'max' (have: low, medium, high, ultra)", out);
}

TEST(Cli, BadInputsFailCleanly) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png";
    std::ofstream(dir.path / "bad.json") << "{ \"models\": [ ";
    std::ofstream(dir.path / "unknown.json") << R"({"render": {"aaa": 1}})";
    std::ofstream(dir.path / "garbage.obj") << "\x01\x02\x03 not an obj";
    std::ofstream(dir.path / "badobj.json") << R"({"models": [{"path": "garbage.obj"}]})";
    std::ofstream(dir.path / "trunc.gltf") << R"({"asset": {"version": "2.0"}, "buffers": [)";
    std::ofstream(dir.path / "badgltf.json") << R"({"models": [{"path": "trunc.gltf"}]})";
    std::ofstream(dir.path / "bad.png") << "\x89PNG\r\n\x1a\nnope";
    std::ofstream(dir.path / "badpng.json") << R"({"models": [{"shape": "box", "material": {"base_color_texture": "bad.png"}}]})";
    std::string o = " -o " + out.string();
    std::string d = "render " + dir.path.string() + "/";
    std::string p = dir.path.string() + "/";

    expectCleanFailure(run(d + "missing.json" + o), p + "missing.json: file not found", out);
    expectCleanFailure(run(d + "bad.json" + o), p + "bad.json: malformed JSON", out);
    expectCleanFailure(run(d + "unknown.json" + o), p + "unknown.json: render.aaa: unknown field", out);
    expectCleanFailure(run(d + "badobj.json" + o), p + "garbage.obj: ", out);
    expectCleanFailure(run(d + "badgltf.json" + o), p + "trunc.gltf: ", out);
    expectCleanFailure(run(d + "badpng.json" + o), p + "bad.png: cannot decode image", out);
    expectCleanFailure(run("render demo --width 100000" + o), "--width", out);
    expectCleanFailure(run("render demo --width 8192 --height 8192 --set render.aa=ssaa --set render.ssaa_factor=4" + o),
                       "render: render size", out);
    expectCleanFailure(run("render demo --set render.aa=fxaa" + o), "--set: 'render.aa=fxaa': render.aa: 'fxaa' is not one of", out);
    expectCleanFailure(run("render demo --set nonsense" + o), "--set: 'nonsense': expected path=value", out);
}

// --accumulate renders the truth of one camera effect: with neither, both, or autofocus it says
// why, and a bad camera field in a scene names it.
TEST(Cli, AccumulateAndCameraFieldsFailCleanly) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png";
    std::string o = " --width 32 --height 18 --accumulate 2 -o " + out.string();
    expectCleanFailure(run("render demo --effects tonemap" + o), "--accumulate: renders the truth of dof or motion_blur", out);
    expectCleanFailure(run("render demo --effects dof,motion_blur" + o), "--accumulate: one camera effect at a time", out);
    expectCleanFailure(run("render demo --effects dof --set post.dof.autofocus=true" + o), "--accumulate: the reference focuses", out);
    expectCleanFailure(run("render demo --set camera.aperture=0 -o " + out.string()),
                       "--set: 'camera.aperture=0': camera.aperture: the f-number must be > 0", out);
    std::ofstream(dir.path / "lens.json") << R"({"camera": {"shutter": -1}})";
    expectCleanFailure(run("render " + (dir.path / "lens.json").string() + " -o " + out.string()),
                       (dir.path / "lens.json").string() + ": camera.shutter: the shutter time (s) must be >= 0", out);
}

// --camera picks one of a scene's cameras on every scene command: a wrong name or index is one
// line naming the file and listing the cameras; the right one renders another image.
TEST(Cli, CameraPicksOneOfTheScenesCameras) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png", scene = dir.path / "two.json";
    std::ofstream(scene) << R"({"models": [{"shape": "box", "material": {"base_color": [0.9, 0.1, 0.1]}}],
      "lights": [{"type": "directional", "direction": [0, -1, 0.5], "intensity": 3}], "environment": {"color": [0.1, 0.1, 0.1]},
      "cameras": [{"name": "front", "position": [0, 0, -3]}, {"name": "away", "position": [0, 0, -3], "target": [0, 0, -6]}]})";
    const std::string s = scene.string();
    for (std::string cmd : {"render", "bench", "study", "view"}) {
        const std::string o = cmd == "view" ? "" : " -o " + out.string();  // the viewer writes nothing
        expectCleanFailure(run(cmd + " " + s + " --camera side" + o), s + ": --camera side: no camera of that name (cameras: front, away)",
                           out);
        expectCleanFailure(run(cmd + " " + s + " --camera 2" + o),
                           s + ": --camera 2: out of range, the scene has 2 camera(s): 0..1 (front, away)", out);
    }
    auto redOf = [&](const std::string& camera) {
        EXPECT_EQ(run("render " + s + " --width 32 --height 18 --effects tonemap --camera " + camera + " -o " + out.string()).code, 0);
        afterglow::Image img = afterglow::loadImage(out);
        double red = 0;
        for (size_t i = 0; i < img.u8.size(); i += 4) red += img.u8[i] - img.u8[i + 1];
        fs::remove(out);
        return red / double(img.u8.size() / 4);
    };
    EXPECT_GT(redOf("front"), 8.0) << "the red box is in the front camera's view";
    EXPECT_LT(redOf("1"), 2.0) << "the camera looking away sees no red";
    EXPECT_GT(redOf("0"), 8.0);
}

TEST(Cli, MissingDeviceOrDriverIsOneClearMessage) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png";
    expectCleanFailure(run("render demo --width 64 --height 36 -o " + out.string() + " --device no-such-gpu"),
                       "vulkan: no Vulkan 1.3 device matches 'no-such-gpu'", out);
    expectCleanFailure(run("render demo --width 64 --height 36 -o " + out.string(),
                           "VK_DRIVER_FILES=/nonexistent.json VK_ICD_FILENAMES=/nonexistent.json "),
                       "vulkan: no Vulkan", out);
}

TEST(Cli, GpuMemoryBudgetFailsCleanly) {
    afterglow::test::TempDir dir;
    fs::path out = dir.path / "out.png";
    expectCleanFailure(run("render demo --width 64 --height 36 --max-gpu-memory 4 -o " + out.string()), "vulkan: out of GPU memory", out);
}

TEST(Cli, RendersPngExrTimingsAndGraph) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    Result r = run("render demo --width 64 --height 36" + std::string(test::validateFlag()) + " -o " + d + "a.png --exr " + d +
                   "a.exr --timings " + d + "t.json --graph " + d + "g.dot");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"a.png", "a.exr", "t.json", "g.dot"}) EXPECT_TRUE(fs::exists(dir.path / f)) << f;
    std::ifstream t(dir.path / "t.json");
    std::string json((std::istreambuf_iterator<char>(t)), {});
    auto [shadow, surface] = test::geometryPassNames(Json::parse(json).value("geometry", ""));
    for (const std::string& pass : {shadow, surface, std::string("lighting"), std::string("tonemap"), std::string("device")})
        EXPECT_NE(json.find("\"" + pass + "\""), std::string::npos) << pass;
}

namespace {

std::string fileText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Width and height from a PNG's IHDR chunk (big-endian, bytes 16..23).
std::pair<int, int> pngSize(const fs::path& p) {
    std::string b = fileText(p);
    auto be = [&](size_t at) {
        return (uint8_t(b[at]) << 24) | (uint8_t(b[at + 1]) << 16) | (uint8_t(b[at + 2]) << 8) | uint8_t(b[at + 3]);
    };
    return b.size() < 24 ? std::pair{0, 0} : std::pair{int(be(16)), int(be(20))};
}

}  // namespace

TEST(Cli, OutputsNeverReplaceInputsOrDevices) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    fs::path scene = dir.path / "scene.json";
    afterglow::Image tex;
    tex.width = tex.height = 1;
    tex.u8 = {200, 100, 50, 255};
    afterglow::writePng(dir.path / "tex.png", tex);
    std::ofstream(scene)
        << R"({"models": [{"shape": "box", "material": {"base_color_texture": "tex.png"}}], "lights": [{"type": "directional"}]})";
    const std::string before = fileText(scene), texBefore = fileText(dir.path / "tex.png");
    ASSERT_EQ(::mkfifo((dir.path / "fifo").c_str(), 0600), 0);  // stands in for /dev/null
    fs::create_symlink(dir.path / "fifo", dir.path / "fifo.png");
    std::string r = "render " + d + "scene.json --width 16 --height 9 ";
    for (const std::string& opts : {"-o " + d + "fifo.png", "--exr " + d + "fifo", "--timings " + d + "fifo", "--graph " + d + "fifo"}) {
        Result res = run(r + opts);
        EXPECT_NE(res.code, 0) << opts;
        EXPECT_NE(res.err.find("not a regular file"), std::string::npos) << opts << ": " << res.err;
    }
    for (const std::string& opts : {"--timings " + d + "scene.json", "-o " + d + "tex.png"}) {
        Result res = run(r + opts);
        std::string target = opts.substr(opts.find(' ') + 1);
        EXPECT_EQ(res.err, "error: " + target + ": is an input of this run: not writing an output over it\n") << opts;
    }
    // An EXR over the scene file is refused before the scene is read, for its name.
    EXPECT_EQ(run(r + "--exr " + d + "scene.json").err, "error: " + d + "scene.json: --exr writes .exr files: the name must end in .exr\n");
    EXPECT_EQ(fileText(scene), before);
    EXPECT_EQ(fileText(dir.path / "tex.png"), texBefore) << "the texture the scene reads stays";
    EXPECT_TRUE(fs::is_fifo(dir.path / "fifo"));
    Result jpg = run(r + "-o " + d + "x.jpeg");
    ASSERT_EQ(jpg.code, 0) << jpg.err;
    EXPECT_EQ(fileText(dir.path / "x.jpeg").substr(0, 2), "\xFF\xD8") << "JPEG bytes under a JPEG name";
    expectCleanFailure(run(r + "-o " + d + "x.tiff"), d + "x.tiff: cannot write images as '.tiff': use .png or .jpg", dir.path / "x.tiff");
    Result made = run(r + "-o " + d + "new/dir/x.png");
    EXPECT_EQ(made.code, 0) << made.err;
    EXPECT_NE(made.err.find("created folder " + d + "new/dir"), std::string::npos) << made.err;
}

// Issue 37's D3 and D4: every output is checked before the frames are rendered, so a run that
// fails for one output leaves none of the others; two outputs may not name one file (through a
// link either), and a name must say what its writer writes.
TEST(Cli, OutputsAreCheckedBeforeTheWorkAndAFailedRunLeavesNothing) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    std::ofstream(dir.path / "scene.json") << R"({"models": [{"shape": "box"}], "lights": [{"type": "directional"}]})";
    std::string r = "render " + d + "scene.json --width 16 --height 9 -o " + d + "x.png ";
    expectCleanFailure(run(r + "--frames 60 --timings " + d + "scene.json"), d + "scene.json: is an input of this run", dir.path / "x.png");
    expectCleanFailure(run(r + "--exr /proc/x.exr"), "/proc/x.exr: cannot write in /proc: ", dir.path / "x.png");
    expectCleanFailure(run(r + "--exr " + d + "x.png"), d + "x.png: --exr writes .exr files: the name must end in .exr",
                       dir.path / "x.png");
    expectCleanFailure(run(r + "--timings " + d + "t.txt"), d + "t.txt: --timings writes .json files", dir.path / "x.png");
    expectCleanFailure(run(r + "--graph " + d + "g.png"), d + "g.png: --graph writes .dot files: the name must end in .dot or .gv",
                       dir.path / "x.png");
    std::string seq = "render " + d + "scene.json --width 16 --height 9 --frames 3 --frames-dir " + d + "frames ";
    expectCleanFailure(run(seq + "--video " + d + "v.avi"), d + "v.avi: --video writes .mp4 files", dir.path / "frames");
    expectCleanFailure(run(seq + "--video /proc/v.mp4"), "/proc/v.mp4: cannot write in /proc: ", dir.path / "frames");
    fs::create_symlink(dir.path / "x.png", dir.path / "x.exr");  // dangling until x.png is written
    expectCleanFailure(run(r + "--exr " + d + "x.exr"), d + "x.exr: is also the output of -o: two outputs cannot share one file",
                       dir.path / "x.png");
    Result fine = run(r + "--exr " + d + "y.exr --timings " + d + "t.json --graph " + d + "g.gv");
    EXPECT_EQ(fine.code, 0) << fine.err;
    for (const char* f : {"x.png", "y.exr", "t.json", "g.gv"}) EXPECT_TRUE(fs::exists(dir.path / f)) << f;
    for (auto& e : fs::directory_iterator(dir.path))
        EXPECT_EQ(e.path().filename().string().find(".afterglow-probe"), std::string::npos) << "probe left: " << e.path();
}

// Issue 37's D8 and D10: XDG_CACHE_HOME set but empty counts as unset, so the caches go under
// $HOME/.cache, not into the current folder (run from the binary's folder, "afterglow/shaders"
// collided with the binary); a cache folder made on the first run is not an output anyone named,
// so it gets no "created folder" warning. (A relative value: File.UserCacheDirFollowsTheXdgRules.)
TEST(Cli, CachesFollowTheXdgRulesAndAreMadeWithoutAWord) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    fs::create_directory(dir.path / "cwd");
    // The shader cache seeded from this user's, so the run compiles nothing (20 s cold); the
    // prefiltered environment's folder is the one it makes.
    fs::path shaders = afterglow::userCacheDir("shaders");
    std::error_code ec;
    fs::create_directories(dir.path / "home/.cache/afterglow");
    if (fs::is_directory(shaders)) fs::copy(shaders, dir.path / "home/.cache/afterglow/shaders", fs::copy_options::recursive, ec);
    Result r = run("render demo --width 16 --height 9 -o " + d + "a.png", fmt::format("cd {}cwd && HOME={}home XDG_CACHE_HOME= ", d, d));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("created folder"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("not written"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir.path / "cwd")) << "nothing in the current folder";
    EXPECT_FALSE(fs::is_empty(dir.path / "home/.cache/afterglow/shaders")) << "the shader cache under $HOME/.cache";
    EXPECT_TRUE(fs::is_directory(dir.path / "home/.cache/afterglow/ibl")) << "made by this run, without a word";
}

TEST(Cli, OneSideKeepsTheDefaultAspect) {
    afterglow::test::TempDir dir;
    ASSERT_EQ(run("render demo --width 64 -o " + (dir.path / "w.png").string()).code, 0);
    EXPECT_EQ(pngSize(dir.path / "w.png"), std::pair(64, 36));
    ASSERT_EQ(run("render demo --height 18 -o " + (dir.path / "h.png").string()).code, 0);
    EXPECT_EQ(pngSize(dir.path / "h.png"), std::pair(32, 18));
}

TEST(Cli, MessagesSayWhatIsActuallyWrong) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    fs::path out = dir.path / "out.png";
    std::string o = " --width 16 --height 9 -o " + out.string();
    // A GLB cut short: assimp says "No suitable reader found".
    std::string glb = fileText("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    std::ofstream(dir.path / "cut.glb", std::ios::binary) << glb.substr(0, glb.size() / 2);
    std::ofstream(dir.path / "cut.json") << R"({"models": [{"path": "cut.glb"}]})";
    expectCleanFailure(run("render " + d + "cut.json" + o),
                       d + "cut.glb: truncated GLB: the header says " + std::to_string(glb.size()) + " bytes, the file has " +
                           std::to_string(glb.size() / 2),
                       out);
    fs::create_symlink("loop2.json", dir.path / "loop1.json");
    fs::create_symlink("loop1.json", dir.path / "loop2.json");
    expectCleanFailure(run("render " + d + "loop1.json" + o), d + "loop1.json: symlink loop", out);
    std::ofstream(dir.path / "big.json") << R"({"camera": {"position": [0, 0, 1e999]}})";
    expectCleanFailure(run("render " + d + "big.json" + o), d + "big.json: malformed JSON: number overflow parsing '1e999'", out);
    expectCleanFailure(run("render demo --set camera.position=[0,0,1e39]" + o),
                       "--set: 'camera.position=[0,0,1e39]': camera.position: 1e+39 is out of range", out);
    expectCleanFailure(run("render demo --set bloom.intensity=x" + o),
                       "--set: 'bloom.intensity=x': post.bloom.intensity: expected a number", out);
    // The help's example names exist with MSAA (the demo's) and without, and a wrong name lists
    // the names this frame has.
    for (const char* aa : {"msaa", "none"}) {
        Result named = run(std::string("render demo --debug-view lighting.depth --set render.aa=") + aa + o);
        EXPECT_EQ(named.code, 0) << aa << ": " << named.err;
        fs::remove(out);
    }
    Result wrong = run("render demo --debug-view lighting.dept" + o);
    expectCleanFailure(wrong, "debug view: no resource named 'lighting.dept' in this frame; the single-sample images are: ", out);
    EXPECT_NE(wrong.err.find("lighting.normal"), std::string::npos) << wrong.err;
}

namespace {

// The mean x of the pixels brighter than half (the emissive box's centre), in pixels.
double brightCentreX(const fs::path& png) {
    afterglow::Image img = afterglow::loadImage(png);
    double sum = 0, n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.u8[(size_t(y) * img.width + x) * 4 + 1] > 128) sum += x, ++n;
    return n > 0 ? sum / n : -1.0;
}

}  // namespace

TEST(Cli, FramesAdvanceTheScenesTime) {
    afterglow::test::TempDir dir;
    std::ofstream(dir.path / "moving.json") << R"({
      "models": [{"shape": "box", "scale": 0.5, "material": {"base_color": [0, 0, 0], "emissive": [1, 1, 1]},
                  "animation": {"loop": false, "keyframes": [{"time": 0, "position": [-1, 0, 0]}, {"time": 1, "position": [1, 0, 0]}]}}],
      "environment": {"color": [0, 0, 0], "ibl": false},
      "camera": {"position": [0, 0, -4], "target": [0, 0, 0], "fov": 40},
      "render": {"aa": "none"}
    })";
    std::string scene = (dir.path / "moving.json").string(), d = dir.path.string() + "/";
    Result seq = run("render " + scene + " --width 64 --height 36 --effects none" + std::string(test::validateFlag()) +
                     " --frames 3 --fps 2 --frames-dir " + d + "f");
    ASSERT_EQ(seq.code, 0) << seq.err;
    double x0 = brightCentreX(dir.path / "f/frame_00000.png"), x1 = brightCentreX(dir.path / "f/frame_00001.png"),
           x2 = brightCentreX(dir.path / "f/frame_00002.png");
    EXPECT_NEAR(x1, 31.5, 1.0) << "at 0.5 s the box is in the middle";
    EXPECT_GT(std::abs(x1 - x0), 8.0) << "it moves by about a fifth of the view each half second";
    EXPECT_NEAR(x2 - x1, x1 - x0, 1.0);
    Result still = run("render " + scene + " --width 64 --height 36 --effects none --time 1 -o " + d + "t1.png");
    ASSERT_EQ(still.code, 0) << still.err;
    EXPECT_NEAR(brightCentreX(dir.path / "t1.png"), x2, 0.5) << "--time 1 renders the scene at 1 s";
}

// A camera path through TAA: one renderer renders every frame, so the history carries over and a
// still view converges toward supersampling frame by frame; ffmpeg (in ./run's packages) encodes
// the frames to an MP4 of that many frames at that size.
TEST(Cli, TaaFramesConvergeAndEncodeToMp4) {
    afterglow::test::TempDir dir;
    std::ofstream(dir.path / "edge.json") << R"({
      "models": [{"shape": "box", "rotation": [0, 0, 17], "scale": [1.4, 0.7, 0.1], "material": {"base_color": [0, 0, 0], "emissive": [1, 1, 1]}}],
      "environment": {"color": [0, 0, 0], "ibl": false},
      "camera": {"position": [0, 0, -3], "target": [0, 0, 0], "fov": 40},
      "render": {"aa": "none"}
    })";
    std::ofstream(dir.path / "still.json") << R"({"fps": 8, "keyframes": [
      {"time": 0, "position": [0, 0, -3], "target": [0, 0, 0], "fov": 40}, {"time": 1.875, "position": [0, 0, -3], "target": [0, 0, 0], "fov": 40}]})";
    std::string scene = (dir.path / "edge.json").string(), d = dir.path.string() + "/";
    Result seq = run("render " + scene + " --width 64 --height 36 --effects tonemap,taa" + std::string(test::validateFlag()) +
                     " --camera-path " + d + "still.json --frames-dir " + d + "f --video " + d + "v.mp4");
    ASSERT_EQ(seq.code, 0) << seq.err;
    Result ref = run("render " + scene + " --width 64 --height 36 --effects tonemap --set render.aa=ssaa --set render.ssaa_factor=4 -o " +
                     d + "ref.png");
    ASSERT_EQ(ref.code, 0) << ref.err;
    afterglow::Image r = afterglow::loadImage(dir.path / "ref.png");
    auto error = [&](const fs::path& p) {
        afterglow::Image a = afterglow::loadImage(p);
        double s = 0.0;
        for (size_t i = 0; i < a.u8.size(); i += 4) s += std::abs(int(a.u8[i]) - int(r.u8[i]));
        return s / double(a.u8.size() / 4);
    };
    double first = error(dir.path / "f/frame_00000.png"), last = error(dir.path / "f/frame_00015.png");
    EXPECT_LT(last, 0.5 * first) << "frame 16 accumulates the 15 before it: " << last << " vs " << first;
    ASSERT_GT(fs::file_size(dir.path / "v.mp4"), 0u);
    std::string probe =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
        (dir.path / "v.mp4").string() + "'";
    FILE* p = popen(probe.c_str(), "r");
    std::array<char, 256> buf{};
    std::string out(buf.data(), fread(buf.data(), 1, buf.size() - 1, p));
    pclose(p);
    EXPECT_EQ(out, "h264,64,36,16\n");
}

// render --shard i/N writes the i-th of N ranges of a path's frames, numbered as in the whole
// path: with a warm-up before its range, even TAA's history matches the unsharded render
// exactly (here the second half starts at frame 8, the warm-up's length). The Slurm merge script
// encodes them once every shard's note is there, and names a missing shard otherwise.
TEST(Cli, PathShardsRenderTheirFramesAndMergeIntoOneVideo) {
    afterglow::test::TempDir dir;
    std::ofstream(dir.path / "scene.json") << R"({
      "models": [{"shape": "box", "rotation": [0, 30, 17], "material": {"base_color": [0.8, 0.3, 0.2]}}],
      "lights": [{"type": "directional", "direction": [0.3, -1, 0.5], "intensity": 2}], "environment": {"color": [0.2, 0.2, 0.25]}})";
    std::ofstream(dir.path / "pan.json") << R"({"fps": 8, "keyframes": [
      {"time": 0, "position": [-1, 0.5, -3], "target": [0, 0, 0]}, {"time": 1.875, "position": [1, 0.8, -3], "target": [0, 0, 0]}]})";
    const std::string d = dir.path.string() + "/",
                      base = "render " + d + "scene.json --width 48 --height 27 --effects tonemap,taa --camera-path " + d + "pan.json";
    ASSERT_EQ(run(base + " --frames-dir " + d + "whole").code, 0);
    for (int i = 0; i < 2; ++i) ASSERT_EQ(run(base + " --frames-dir " + d + "parts --shard " + std::to_string(i) + "/2").code, 0) << i;
    for (int f = 0; f < 16; ++f) {
        const std::string name = fmt::format("frame_{:05d}.png", f);
        EXPECT_EQ(afterglow::loadImage(dir.path / "whole" / name).u8, afterglow::loadImage(dir.path / "parts" / name).u8) << name;
    }
    EXPECT_FALSE(fs::exists(dir.path / "parts/frame_00016.png"));
    std::ifstream note(dir.path / "parts/shard_1_of_2.json");
    EXPECT_EQ(afterglow::Json::parse(note), (afterglow::Json{{"first", 8}, {"last", 15}, {"frames", 16}, {"fps", 8.0}}));
    const std::string merge = std::string(AFTERGLOW_SOURCE_DIR) + "/tools/slurm/path-merge.sbatch " + d + "parts " + d + "v.mp4 2>&1";
    ASSERT_EQ(std::system((merge + " >/dev/null").c_str()), 0);
    FILE* p = popen(
        ("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 " + d + "v.mp4").c_str(), "r");
    std::array<char, 512> buf{};
    std::string frames(buf.data(), fread(buf.data(), 1, buf.size() - 1, p));
    pclose(p);
    EXPECT_EQ(frames, "16\n");
    fs::remove(dir.path / "parts/shard_0_of_2.json");  // as a task killed before it finished its range
    FILE* m = popen(merge.c_str(), "r");
    std::string err(buf.data(), fread(buf.data(), 1, buf.size() - 1, m));
    EXPECT_NE(pclose(m), 0);
    EXPECT_EQ(err.rfind("error: " + d + "parts: missing shard(s) 0 of 2", 0), 0u) << err;
    fs::path out = dir.path / "x.png";
    expectCleanFailure(run("render " + d + "scene.json --shard 0/2 -o " + out.string()), "--shard: renders a range of a sequence's frames",
                       out);
    expectCleanFailure(run(base + " --frames-dir " + d + "y --shard 2/2 -o " + out.string()), "--shard: '2/2': i must be 0..1", out);
    expectCleanFailure(run(base + " --frames-dir " + d + "y --shard 0/2 --video " + d + "y.mp4"), "--video: a shard has only some",
                       dir.path / "y.mp4");
}
