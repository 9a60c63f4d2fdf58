// A model file where a scene is expected opens with a sun, a sky and a camera framing it (it was
// parsed as a scene file: "accessors: unknown field"); a scene that nothing lights says so.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "asset/image.h"
#include "support/gpu_fixture.h"  // TempDir

namespace fs = std::filesystem;
using namespace afterglow;

namespace {

// Runs the executable; returns its exit code and puts stdout + stderr in `out`.
int run(const std::string& args, std::string& out) {
    FILE* p = popen((std::string(AFTERGLOW_EXE) + " " + args + " 2>&1").c_str(), "r");
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kGltfModels = "/usr/share/assimp/models/glTF2/";

}  // namespace

TEST(ModelOpen, AGltfOrGlbOpensFramedWithLightAndSky) {
    test::TempDir dir;
    for (std::string model : {"BoxTextured-glTF/BoxTextured.gltf", "2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
        std::string out, png = (dir.path / "depth.png").string();
        // The depth view: sky is dark blue (0, 0, 0.1), geometry grey by its depth.
        ASSERT_EQ(run("render " + kGltfModels + model + " --width 64 --height 36 --debug-view gbuffer.depth -o " + png, out), 0) << out;
        Image d = loadImage(png);
        int geometry = 0;
        for (size_t i = 0; i < d.u8.size(); i += 4) geometry += d.u8[i] > 0;
        double share = double(geometry) / (d.width * d.height);
        const uint8_t* centre = &d.u8[(size_t(18) * d.width + 32) * 4];
        EXPECT_GT(int(centre[0]), 0) << model << ": the model is in the middle of the frame";
        EXPECT_GT(share, 0.08) << model << ": framed close enough to see";
        EXPECT_LT(share, 0.9) << model << ": all of it in view";
        out.clear();
        ASSERT_EQ(run("render " + kGltfModels + model + " --width 64 --height 36 -o " + png, out), 0) << out;
        Image lit = loadImage(png);
        double mean = 0;
        for (size_t i = 0; i < lit.u8.size(); i += 4) mean += lit.u8[i + 1];
        EXPECT_GT(mean / (lit.width * lit.height), 20.0) << model << ": lit by the default sun and sky";
        EXPECT_EQ(out.find("warn"), std::string::npos) << out;
    }
}

TEST(ModelOpen, ASceneWithNoLightAndNoEnvironmentWarns) {
    test::TempDir dir;
    std::ofstream(dir.path / "dark.json") << R"({"models": [{"shape": "box"}]})";
    std::string out;
    ASSERT_EQ(run("render " + (dir.path / "dark.json").string() + " --width 32 --height 18 -o " + (dir.path / "d.png").string(), out), 0)
        << out;
    EXPECT_NE(out.find("no light with intensity and no environment"), std::string::npos) << out;
    EXPECT_NE(out.find("dark.json"), std::string::npos) << "names the scene: " << out;
}
