// One test per limit: each gives a one-line error naming the file and the limit.
#include "core/limits.h"

#include <gtest/gtest.h>

#include <fstream>

#include "asset/scene.h"
#include "core/error.h"
#include "core/sanitizer.h"
#include "support/gpu_fixture.h"  // TempDir, containedUnderAsan, errorOf

using namespace afterglow;

namespace {

Json shapes(size_t n, const char* shape = "plane") {
    Json m = Json::array();
    for (size_t i = 0; i < n; ++i) m.push_back({{"shape", shape}});
    return {{"models", m}};
}

}  // namespace

TEST(Limits, ImageSize) {
    Limits l;
    l.maxImageSize = 64;
    ScopedLimits scope(l);
    EXPECT_EQ(test::errorOf([] { loadImage("/usr/share/assimp/models/OBJ/SpiderTex.jpg"); }),
              "/usr/share/assimp/models/OBJ/SpiderTex.jpg: image is 249x250, larger than the limit of 64x64");
}

TEST(Limits, Vertices) {
    Limits l;
    l.maxVertices = 100;
    ScopedLimits scope(l);
    EXPECT_EQ(test::errorOf([] { parseScene(shapes(30), "s.json"); }), "s.json: scene has 120 vertices, more than the limit of 100");
    EXPECT_NE(test::errorOf([] {
                  Scene s;
                  importModel(s, "/usr/share/assimp/models/Collada/duck.dae");
              }).find("more than the limit of 100 vertices"),
              std::string::npos);
}

TEST(Limits, Indices) {
    Limits l;
    l.maxIndices = 50;
    ScopedLimits scope(l);
    EXPECT_EQ(test::errorOf([] { parseScene(shapes(10), "s.json"); }), "s.json: scene has 60 indices, more than the limit of 50");
}

TEST(Limits, InstancesAndModels) {
    Limits l;
    l.maxInstances = 5;
    l.maxModels = 8;
    ScopedLimits scope(l);
    EXPECT_EQ(test::errorOf([] { parseScene(shapes(6), "s.json"); }), "s.json: scene has 6 model instances, more than the limit of 5");
    EXPECT_EQ(test::errorOf([] { parseScene(shapes(9), "s.json"); }), "s.json: models: more than the limit of 8 models");
    EXPECT_NE(test::errorOf([] {
                  Scene s;
                  importModel(s, "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
              }).find("more than the limit of 5 mesh instances"),
              std::string::npos);
}

TEST(Limits, ModelImportTime) {
    // A 1 ms budget is far less than assimp needs for this model (tens of ms): the import is
    // given up with one line instead of waiting on it.
    Limits l;
    l.maxImportSeconds = 0.001;
    ScopedLimits scope(l);
    const char* glb = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    EXPECT_EQ(test::errorOf([&] {
                  Scene s;
                  importModel(s, glb);
              }),
              std::string(glb) + ": cannot import model: assimp did not finish within the limit of 0.001 s");
}

TEST(Limits, ModelImportMemory) {
    // 2CylinderEngine.glb is 1.7 MB; assimp needs several times that to import it.
    Limits l;
    l.maxImportBytes = 1 << 20;
    l.maxImportSeconds = 10;  // see containedUnderAsan
    ScopedLimits scope(l);
    const char* glb = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    std::string e = test::errorOf([&] {
        Scene s;
        importModel(s, glb);
    });
    if (AFTERGLOW_ASAN && test::containedUnderAsan(e)) return;
    EXPECT_EQ(e, std::string(glb) + ": cannot import model: assimp ran out of memory (the import may use 1 MiB)");
}

TEST(Limits, Lights) {
    Limits l;
    l.maxLights = 2;
    ScopedLimits scope(l);
    Json doc = {{"lights", {{{"type", "point"}}, {{"type", "point"}}, {{"type", "point"}}}}};
    EXPECT_EQ(test::errorOf([&] { parseScene(doc, "s.json"); }), "s.json: lights: more than the limit of 2 lights");
}

TEST(Limits, OutputSizeFromTheCommandLine) {
    test::TempDir dir;
    std::string cmd = std::string(AFTERGLOW_EXE) + " render demo --width 16384 --height 16384 --set render.aa=ssaa -o " +
                      (dir.path / "x.png").string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    char buf[512] = {0};
    size_t n = fread(buf, 1, sizeof(buf) - 1, p);
    pclose(p);
    EXPECT_EQ(std::string(buf, n), "error: render: render size 32768x32768 (with SSAA 2×) exceeds the limit of 16384\n");
    EXPECT_FALSE(std::filesystem::exists(dir.path / "x.png"));
}
