// Bad input at the command line: one-line error naming the file and the problem, non-zero exit,
// no output file written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>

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
    std::ofstream(dir.path / "badpng.json")
        << R"({"models": [{"shape": "box", "material": {"base_color_texture": "bad.png"}}]})";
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
    expectCleanFailure(run("render demo --set render.aa=fxaa" + o),
                       "(built-in scene): render.aa: 'fxaa' is not one of", out);
    expectCleanFailure(run("render demo --set nonsense" + o), "--set: 'nonsense': expected path=value", out);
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
    expectCleanFailure(run("render demo --width 64 --height 36 --max-gpu-memory 4 -o " + out.string()),
                       "vulkan: out of GPU memory", out);
}

TEST(Cli, RendersPngExrTimingsAndGraph) {
    afterglow::test::TempDir dir;
    std::string d = dir.path.string() + "/";
    Result r = run("render demo --width 64 --height 36 --validate -o " + d + "a.png --exr " + d + "a.exr --timings " + d +
                "t.json --graph " + d + "g.dot");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"a.png", "a.exr", "t.json", "g.dot"}) EXPECT_TRUE(fs::exists(dir.path / f)) << f;
    std::ifstream t(dir.path / "t.json");
    std::string json((std::istreambuf_iterator<char>(t)), {});
    for (const char* pass : {"\"shadow\"", "\"gbuffer\"", "\"lighting\"", "\"tonemap\"", "\"device\""})
        EXPECT_NE(json.find(pass), std::string::npos) << pass;
}
