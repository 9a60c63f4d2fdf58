// Loaders on real files from Debian's packages and on broken ones.
#include <gtest/gtest.h>

#include <fstream>

#include "asset/scene.h"
#include "core/error.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;

static const std::string kLoaderModels = "/usr/share/assimp/models/";

static std::string importError(const std::filesystem::path& p) {
    Scene s;
    try {
        importModel(s, p);
    } catch (const Error& e) { return e.what(); }
    return "";
}

TEST(Loaders, ObjWithBackslashTexturePaths) {
    Scene s;
    ImportedModel m = importModel(s, kLoaderModels + "OBJ/spider.obj");
    EXPECT_GT(m.parts.size(), 0u);
    EXPECT_EQ(s.textures.size(), 5u) << "map_Kd paths written with '\\' resolve";
    bool phong = true;
    for (const Material& mat : s.materials) phong = phong && mat.model == ShadingModel::BlinnPhong;
    EXPECT_TRUE(phong) << "OBJ/MTL materials use the Blinn-Phong model";
    for (const Mesh& mesh : s.meshes)
        for (const Vertex& v : mesh.vertices) ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3);
}

TEST(Loaders, GltfMetallicRoughnessWithTexture) {
    Scene s;
    importModel(s, kLoaderModels + "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_TRUE(s.textures[0].srgb) << "base colour is sRGB";
    const Material& m = s.materials[size_t(s.meshes[0].material)];
    EXPECT_EQ(m.model, ShadingModel::MetallicRoughness);
    EXPECT_EQ(m.baseColorTex, 0);
    EXPECT_EQ(s.meshes[0].indices.size(), 36u);
}

TEST(Loaders, GlbWithEmbeddedTextureAndNodeHierarchy) {
    Scene s;
    ImportedModel m = importModel(s, kLoaderModels + "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_GT(s.textures[0].image.width, 0);
    Scene e;
    ImportedModel engine = importModel(e, kLoaderModels + "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    EXPECT_GT(engine.parts.size(), e.meshes.size()) << "meshes instanced by several nodes";
}

TEST(Loaders, GltfNormalMapsAreLinear) {
    Scene s;
    importModel(s, kLoaderModels + "glTF2/ClearCoat-glTF/ClearCoatTest.gltf");
    bool sawNormal = false;
    for (const Material& m : s.materials)
        if (m.normalTex >= 0) {
            sawNormal = true;
            EXPECT_FALSE(s.textures[size_t(m.normalTex)].srgb);
        }
    EXPECT_TRUE(sawNormal);
}

TEST(Loaders, DaeAndPly) {
    Scene s;
    importModel(s, kLoaderModels + "Collada/duck.dae");
    EXPECT_GT(s.meshes.size(), 0u);
    Scene p;
    importModel(p, kLoaderModels + "PLY/cube.ply");
    EXPECT_EQ(p.meshes.size(), 1u);
    for (const Vertex& v : p.meshes[0].vertices) EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-3) << "tangents generated";
}

TEST(Loaders, NodeSelection) {
    Scene s;
    ImportedModel m = importModel(s, kLoaderModels + "Collada/teapot_instancenodes.DAE", "Teapot01-node");
    EXPECT_EQ(m.parts.size(), 1u);
    Scene all;
    EXPECT_EQ(importModel(all, kLoaderModels + "Collada/teapot_instancenodes.DAE").parts.size(), 2u) << "the file instances it twice";
    Scene none;
    try {
        importModel(none, kLoaderModels + "Collada/duck.dae", "no-such-node");
        FAIL();
    } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("no node named 'no-such-node'"), std::string::npos); }
}

TEST(Loaders, BrokenModelsAreOneLineErrors) {
    test::TempDir dir;
    std::ofstream(dir.path / "garbage.obj") << "this is not\x01\x02 an obj\nf 1 2 3\n";
    std::ofstream(dir.path / "truncated.gltf") << R"({"asset": {"version": "2.0"}, "meshes": [ {"primitives": [)";
    std::ofstream(dir.path / "empty.ply") << "";
    for (const char* f : {"garbage.obj", "truncated.gltf", "empty.ply"}) {
        std::string e = importError(dir.path / f);
        EXPECT_EQ(e.rfind((dir.path / f).string() + ": ", 0), 0u) << f << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
    }
    EXPECT_EQ(importError(dir.path / "missing.obj"), (dir.path / "missing.obj").string() + ": file not found");
}

TEST(Loaders, ImagesRealAndBroken) {
    Image exr = loadImage("/usr/share/blender/datafiles/studiolights/world/sunset.exr");
    EXPECT_EQ(exr.width, 1024);
    EXPECT_EQ(exr.height, 512);
    EXPECT_EQ(exr.type, Image::Type::F32);
    float maxv = 0;
    for (float v : exr.f32) maxv = std::max(maxv, v);
    EXPECT_GT(maxv, 1.0f) << "HDR values survive";
    Image jpg = loadImage(kLoaderModels + "OBJ/SpiderTex.jpg");
    EXPECT_GT(jpg.width, 0);
    Image tga = loadImage(kLoaderModels + "Collada/duckCM.tga");
    EXPECT_GT(tga.width, 0);

    test::TempDir dir;
    std::ofstream(dir.path / "bad.png") << "\x89PNG\r\n\x1a\n garbage";
    std::ofstream(dir.path / "bad.exr") << "v/1\x01 truncated";
    for (const char* f : {"bad.png", "bad.exr"}) {
        try {
            loadImage(dir.path / f);
            FAIL() << f;
        } catch (const Error& e) {
            std::string m = e.what();
            EXPECT_EQ(m.rfind((dir.path / f).string() + ": ", 0), 0u) << m;
        }
    }
    // Round trip through our writers.
    Image img;
    img.width = 3;
    img.height = 2;
    img.type = Image::Type::F32;
    img.f32 = {0, 1, 2, 1, 3, 4, 5, 1, 100, 0.5f, 0.25f, 1, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 1};
    writeExr(dir.path / "rt.exr", img);
    Image back = loadImage(dir.path / "rt.exr");
    ASSERT_EQ(back.f32.size(), img.f32.size());
    for (size_t i = 0; i < img.f32.size(); ++i) EXPECT_NEAR(back.f32[i], img.f32[i], 1e-3 * std::max(1.0f, img.f32[i]));
}
