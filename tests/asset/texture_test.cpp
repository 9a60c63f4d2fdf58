// Textures referenced the way real exporters write them (Windows paths, "\..\", percent-encoded
// glTF URIs, images inside a .zae), textures that cannot be found, and glTF's sampler modes.
#include <gtest/gtest.h>

#include <fstream>

#include "asset/scene.h"
#include "asset/texture_lookup.h"
#include "core/error.h"
#include "core/log.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;
namespace fs = std::filesystem;

static const std::string kTextureModels = "/usr/share/assimp/models/";
static const fs::path kBox = kTextureModels + "glTF2/BoxTextured-glTF/";

namespace {

// A one-triangle OBJ whose material's map_Kd is `reference`, written into `dir`.
fs::path objWithTexture(const fs::path& dir, const std::string& name, const std::string& reference) {
    std::ofstream(dir / (name + ".mtl")) << "newmtl m\nKd 1 1 1\nmap_Kd " << reference << "\n";
    std::ofstream(dir / (name + ".obj")) << "mtllib " << name << ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                         << "usemtl m\nf 1/1 2/2 3/3\n";
    return dir / (name + ".obj");
}

void copyPng(const fs::path& to) {
    fs::create_directories(to.parent_path());
    fs::copy_file(kBox / "CesiumLogoFlat.png", to, fs::copy_options::overwrite_existing);
}

// BoxTextured.gltf copied into `dir` with its sampler (and image URI, buffer file and URI) replaced.
fs::path boxWithSampler(const fs::path& dir, const Json& sampler, const std::string& uri = "CesiumLogoFlat.png",
                        const std::string& bin = "BoxTextured0.bin", const std::string& binUri = "BoxTextured0.bin") {
    Json doc = Json::parse(std::ifstream(kBox / "BoxTextured.gltf"));
    doc["samplers"][0] = sampler;
    doc["images"][0]["uri"] = uri;
    doc["buffers"][0]["uri"] = binUri;
    fs::copy_file(kBox / "BoxTextured0.bin", dir / bin, fs::copy_options::overwrite_existing);
    std::ofstream(dir / "box.gltf") << doc.dump();
    return dir / "box.gltf";
}

struct StrictMode {
    StrictMode() { log::setStrict(true); }
    ~StrictMode() { log::setStrict(false); }
};

}  // namespace

TEST(Textures, PercentEncodedGltfUrisAreDecoded) {
    EXPECT_EQ(percentDecode("my%20wood%C3%A9.png"), "my wood\xC3\xA9.png");
    EXPECT_EQ(percentDecode("100%.png"), "100%.png") << "a '%' without two hex digits stays";
    test::TempDir dir;
    copyPng(dir.path / "Cesium Logo\xC3\xA9.png");
    Scene s;
    // Both the image and the buffer (which assimp opens) have spaces and non-ASCII in their names.
    importModel(
        s, boxWithSampler(dir.path, {{"wrapS", 10497}}, "Cesium%20Logo%C3%A9.png", "Box Textured\xC3\xA9.bin", "Box%20Textured%C3%A9.bin"));
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(fs::path(s.textures[0].key).filename().string(), "Cesium Logo\xC3\xA9.png");
}

TEST(Textures, WrongPathsAreFoundByNameNextToTheModel) {
    test::TempDir dir;
    copyPng(dir.path / "beside.png");
    copyPng(dir.path / "textures" / "infolder.png");
    copyPng(dir.path / "Mixed.PNG");
    copyPng(dir.path / "up" / "models" / "OBJ" / "sibling.png");
    const std::pair<std::string, fs::path> cases[] = {
        {"D:/projects/assets/beside.png", dir.path / "beside.png"},  // Windows absolute path
        {"D:\\projects\\assets\\beside.png", dir.path / "beside.png"},
        {"\\..\\elsewhere\\infolder.png", dir.path / "textures" / "infolder.png"},  // leading \..\, then textures/
        {"\\textures\\infolder.png", dir.path / "textures" / "infolder.png"},
        {"file://C:/x/mixed.png", dir.path / "Mixed.PNG"},  // file:// URL, another case
        {"D:\\work\\models\\OBJ\\sibling.png", dir.path / "up" / "models" / "OBJ" / "sibling.png"},
    };
    for (const auto& [reference, expected] : cases) {
        fs::path modelDir = expected.filename() == "sibling.png" ? dir.path / "up" / "models" / "FBX" : dir.path;
        TextureLookup found = locateTexture(modelDir, reference, false);
        EXPECT_EQ(found.file.lexically_normal(), expected.lexically_normal()) << reference;
        EXPECT_TRUE(found.byName) << reference;
    }
    TextureLookup exact = locateTexture(dir.path, "beside.png", false);
    EXPECT_EQ(exact.file, dir.path / "beside.png");
    EXPECT_FALSE(exact.byName);
    // "\..\x" from a Windows exporter means relative to the model, though the slash says root.
    copyPng(dir.path / "sub" / "rel.png");
    fs::create_directories(dir.path / "sub" / "deeper");
    EXPECT_EQ(locateTexture(dir.path / "sub" / "deeper", "\\..\\rel.png", false).file.lexically_normal(),
              (dir.path / "sub" / "rel.png").lexically_normal());

    Scene s;
    importModel(s, objWithTexture(dir.path, "win", "D:\\projects\\assets\\beside.png"));
    ASSERT_EQ(s.textures.size(), 1u) << "the model loads its texture from beside it";
    EXPECT_EQ(s.materials.back().baseColorTex, 0);
}

TEST(Textures, MissingTextureIsAWarningAndStrictMakesItAnError) {
    test::TempDir dir;
    fs::path model = objWithTexture(dir.path, "m", "C:\\nowhere\\missing.png");
    Scene s;
    ImportedModel m = importModel(s, model);
    EXPECT_EQ(m.parts.size(), 1u) << "the model still loads";
    EXPECT_TRUE(s.textures.empty());
    EXPECT_EQ(s.materials.back().baseColorTex, -1) << "the material renders with its neutral default";
    StrictMode strict;
    Scene t;
    try {
        importModel(t, model);
        FAIL() << "--strict makes a missing texture an error";
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_EQ(what.rfind(model.string() + ": texture 'C:\\nowhere\\missing.png' not found", 0), 0u) << what;
        EXPECT_NE(what.find("--strict"), std::string::npos) << what;
    }
}

TEST(Textures, ZaeTexturesAreReadFromTheArchive) {
    for (const char* f : {"Collada/duck.zae", "Collada/human.zae"}) {
        StrictMode strict;  // not found would throw
        Scene s;
        importModel(s, kTextureModels + f);
        ASSERT_EQ(s.textures.size(), 1u) << f;
        EXPECT_NE(s.textures[0].key.find(".zae#"), std::string::npos) << s.textures[0].key;
        EXPECT_GT(s.textures[0].image.width, 0);
    }
}

TEST(Textures, RealFilesWithExportersPathsRender) {
    // Each of these failed to load: a Windows absolute path (.x, .fbx: textures in ../OBJ), a
    // leading "\..\" with the name in another case (DAE).
    const std::pair<const char*, size_t> files[] = {
        {"X/kwxport_test_cubewithvcolors.x", 3}, {"FBX/spider.fbx", 4}, {"Collada/earthCylindrical.DAE", 1}};
    for (const auto& [f, textures] : files) {
        StrictMode strict;
        Scene s;
        importModel(s, kTextureModels + f);
        EXPECT_EQ(s.textures.size(), textures) << f;
    }
}

TEST(Textures, GltfSamplerModesAreKept) {
    test::TempDir dir;
    copyPng(dir.path / "CesiumLogoFlat.png");
    using W = TextureSampler::Wrap;
    using M = TextureSampler::Mip;
    struct Case {
        Json sampler;
        TextureSampler expected;
    };
    const Case cases[] = {
        {Json::object(), {W::Repeat, W::Repeat, false, false, M::Linear}},  // glTF's defaults
        {{{"wrapS", 10497}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9984}},
         {W::Repeat, W::MirroredRepeat, true, true, M::Nearest}},
        {{{"wrapS", 33071}, {"wrapT", 10497}, {"magFilter", 9729}, {"minFilter", 9729}}, {W::Clamp, W::Repeat, false, false, M::None}},
        {{{"wrapS", 33648}, {"wrapT", 33071}, {"minFilter", 9728}}, {W::MirroredRepeat, W::Clamp, false, true, M::None}},
        {{{"minFilter", 9987}}, {W::Repeat, W::Repeat, false, false, M::Linear}},
    };
    for (const Case& c : cases) {
        Scene s;
        importModel(s, boxWithSampler(dir.path, c.sampler));
        ASSERT_EQ(s.textures.size(), 1u);
        EXPECT_TRUE(s.textures[0].sampler == c.expected) << c.sampler.dump();
    }
    // The real file: u runs 0..6 mirrored, v clamped (its right face reads mirrored).
    Scene box;
    importModel(box, kBox / "BoxTextured.gltf");
    ASSERT_EQ(box.textures.size(), 1u);
    EXPECT_EQ(box.textures[0].sampler.wrapU, W::MirroredRepeat);
    EXPECT_EQ(box.textures[0].sampler.wrapV, W::Clamp);
}

TEST(Textures, SameImageWithTwoSamplersIsTwoTextures) {
    Scene s;
    Texture a;
    a.key = "x.png";
    Texture b = a;
    b.sampler.wrapU = TextureSampler::Wrap::Clamp;
    EXPECT_EQ(s.addTexture(a), 0);
    EXPECT_EQ(s.addTexture(b), 1);
    EXPECT_EQ(s.addTexture(a), 0);
}

TEST(Textures, ATextureThatCannotBeDecodedNamesTheModel) {
    test::TempDir dir;
    std::ofstream(dir.path / "broken.png") << "\x89PNG\r\n\x1a\n not really";
    fs::path model = objWithTexture(dir.path, "m", "broken.png");
    std::string err = test::errorOf([&] {
        Scene s;
        importModel(s, model);
    });
    EXPECT_EQ(err.rfind(model.string() + ": texture " + (dir.path / "broken.png").string() + ": cannot decode image", 0), 0u) << err;
}
