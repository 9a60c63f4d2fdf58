// Scene files: valid documents parse, every kind of invalid one is one clear error naming the
// JSON path.
#include <gtest/gtest.h>

#include <fstream>

#include "asset/scene.h"
#include "core/error.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;

namespace {

std::string errorOf(const Json& doc) {
    try {
        parseScene(doc, "scene.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SceneFile, ValidDocumentParses) {
    Json doc = {{"name", "t"},
                {"models", {{{"shape", "sphere"}, {"position", {1, 2, 3}}, {"scale", 2},
                             {"material", {{"base_color", {1, 0, 0}}, {"roughness", 0.3}}}}}},
                {"lights", {{{"type", "spot"}, {"position", {0, 3, 0}}, {"direction", {0, -2, 0}}, {"inner_angle", 10},
                             {"outer_angle", 20}}}},
                {"camera", {{"position", {0, 0, -5}}, {"yaw", 0}, {"pitch", 10}, {"fov", 60}}},
                {"render", {{"aa", "msaa"}, {"msaa_samples", 4}}}};
    Scene s = parseScene(doc, "scene.json");
    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(s.materials[size_t(s.meshes[0].material)].roughness, 0.3f);
    EXPECT_EQ(s.lights[0].type, Light::Type::Spot);
    EXPECT_NEAR(s.lights[0].direction.y, -1.0f, 1e-6) << "directions are normalised";
    EXPECT_EQ(s.render.aa, "msaa");
    EXPECT_GT(s.camera.target.y, 0.0f) << "positive pitch looks up";
}

TEST(SceneFile, DefaultsAreTheSeeds) {
    Scene s = parseScene(Json::object(), "");
    EXPECT_EQ(s.camera.position, glm::vec3(0, 0, -10));
    EXPECT_EQ(s.camera.fov, 45.0f);
    EXPECT_EQ(s.camera.zNear, 0.1f);
    EXPECT_EQ(s.camera.zFar, 1000.0f);
    EXPECT_EQ(s.render.ambient, 0.2f);
}

TEST(SceneFile, UnknownFieldsNameTheirPath) {
    EXPECT_EQ(errorOf({{"modles", Json::array()}}), "scene.json: modles: unknown field");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"material", {{"rougness", 0.5}}}}}}}),
              "scene.json: models[0].material.rougness: unknown field");
    EXPECT_EQ(errorOf({{"render", {{"aa", "none"}, {"bogus", 1}}}}), "scene.json: render.bogus: unknown field");
}

TEST(SceneFile, WrongTypesAndRangesAreErrors) {
    EXPECT_EQ(errorOf({{"camera", {{"fov", "wide"}}}}), "scene.json: camera.fov: expected a number");
    EXPECT_EQ(errorOf({{"camera", {{"fov", 500}}}}), "scene.json: camera.fov: 500 is out of range [1, 179]");
    EXPECT_EQ(errorOf({{"camera", {{"position", {1, 2}}}}}), "scene.json: camera.position: expected an array of 3 numbers");
    EXPECT_EQ(errorOf({{"render", {{"aa", "fxaa"}}}}), "scene.json: render.aa: 'fxaa' is not one of: none, ssaa, msaa");
    EXPECT_EQ(errorOf({{"render", {{"msaa_samples", 2.5}}}}), "scene.json: render.msaa_samples: expected an integer");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"scale", 0}}}}}), "scene.json: models[0].scale: must be finite and non-zero");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"path", "x.obj"}}}}}),
              "scene.json: models[0].path: a model needs exactly one of \"path\" or \"shape\"");
    EXPECT_EQ(errorOf({{"lights", {{{"type", "point"}, {"shadow", true}}}}}),
              "scene.json: lights[0].shadow: shadow maps are supported for directional lights only");
    EXPECT_EQ(errorOf({{"camera", {{"near", 10}, {"far", 1}}}}), "scene.json: camera.far: must be greater than near");
    EXPECT_EQ(errorOf(Json::array()), "scene.json: (root): expected an object");
}

TEST(SceneFile, MissingModelFileNamesTheFile) {
    EXPECT_EQ(errorOf({{"models", {{{"path", "/nonexistent/teapot.obj"}}}}}), "/nonexistent/teapot.obj: file not found");
}

TEST(SceneFile, OverridesApplyBeforeParsing) {
    test::TempDir dir;
    std::ofstream(dir.path / "s.json") << R"({"render": {"aa": "none"}})";
    Scene s = loadScene((dir.path / "s.json").string(), {"render.aa=ssaa", "render.ssaa_factor=3", "camera.fov=30"});
    EXPECT_EQ(s.render.aa, "ssaa");
    EXPECT_EQ(s.render.ssaaFactor, 3);
    EXPECT_EQ(s.camera.fov, 30.0f);
    try {
        loadScene((dir.path / "s.json").string(), {"render.nope=1"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("render.nope: unknown field"), std::string::npos) << e.what();
    }
}

TEST(SceneFile, MalformedJsonNamesFileAndPosition) {
    test::TempDir dir;
    std::ofstream(dir.path / "bad.json") << "{\"models\": [ }";
    try {
        loadScene((dir.path / "bad.json").string());
        FAIL();
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(m.rfind((dir.path / "bad.json").string() + ": malformed JSON at byte", 0), 0u) << m;
    }
}

TEST(SceneFile, DemoDocumentLoads) {
    Scene s = loadScene("demo");
    EXPECT_GT(s.instances.size(), 10u);
    EXPECT_FALSE(s.environment.image.empty());
    EXPECT_GE(s.lights.size(), 2u);
}
