// Scene files: valid documents parse, every kind of invalid one is one clear error naming the
// JSON path.
#include "asset/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/log.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const Json& doc) {
    try {
        parseScene(doc, "scene.json");
    } catch (const Error& e) { return e.what(); }
    return "";
}

}  // namespace

TEST(SceneFile, EveryShippedSceneLoadsWithItsAssets) {
    // scenes/*.json name installed Debian assets: each must load whole (models, sky, LUTs' paths).
    int scenes = 0;
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(AFTERGLOW_SOURCE_DIR) / "scenes")) {
        if (e.path().extension() != ".json") continue;
        Scene s = loadScene(e.path().string());
        EXPECT_FALSE(s.instances.empty()) << e.path();
        ++scenes;
    }
    EXPECT_GE(scenes, 2);
}

TEST(SceneFile, ValidDocumentParses) {
    Json doc = {
        {"name", "t"},
        {"models",
         {{{"shape", "sphere"}, {"position", {1, 2, 3}}, {"scale", 2}, {"material", {{"base_color", {1, 0, 0}}, {"roughness", 0.3}}}}}},
        {"lights", {{{"type", "spot"}, {"position", {0, 3, 0}}, {"direction", {0, -2, 0}}, {"inner_angle", 10}, {"outer_angle", 20}}}},
        {"camera", {{"position", {0, 0, -5}}, {"yaw", 0}, {"pitch", 10}, {"fov", 60}}},
        {"render", {{"aa", "msaa"}, {"msaa_samples", 4}}}};
    Scene s = parseScene(doc, "scene.json");
    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(s.materials[size_t(s.meshes[0].material)].roughness, 0.3f);
    EXPECT_EQ(s.lights[0].type, Light::Type::Spot);
    EXPECT_NEAR(s.lights[0].direction.y, -1.0f, 1e-6) << "directions are normalised";
    EXPECT_EQ(s.render.aa, AntiAliasing::msaa);
    EXPECT_GT(s.camera.target.y, 0.0f) << "positive pitch looks up";
}

TEST(SceneFile, DefaultsAreTheThesisValues) {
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
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"scale", 0}}}}}), "scene.json: models[0].scale: must be non-zero");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"path", "x.obj"}}}}}),
              "scene.json: models[0].path: a model needs exactly one of \"path\" or \"shape\"");
    EXPECT_EQ(errorOf({{"lights", {{{"type", "point"}, {"shadow", true}}}}}),
              "scene.json: lights[0].shadow: shadow maps are supported for directional lights only");
    EXPECT_EQ(errorOf({{"camera", {{"near", 10}, {"far", 1}}}}), "scene.json: camera.far: must be greater than near");
    EXPECT_EQ(errorOf(Json::array()), "scene.json: (root): expected an object");
}

// The physical camera: a focal length gives the FOV on the sensor, the focus defaults to the
// target's distance, EV100 follows Lagarde & de Rousiers; bad values are one-line errors naming
// the field.
TEST(SceneFile, CameraLensFieldsAndTheirErrors) {
    Scene s =
        parseScene({{"camera", {{"position", {0, 0, -8}}, {"focal_length", 50}, {"aperture", 16}, {"shutter", 0.008}}}}, "scene.json");
    EXPECT_NEAR(s.camera.fov, 2.0 * std::atan(12.0 / 50.0) * 180.0 / M_PI, 1e-3);  // 26.99° on 24 mm
    EXPECT_NEAR(s.camera.lens.focusDistance, 8.0f, 1e-5f);
    EXPECT_NEAR(s.camera.lens.apertureDiameter(), 0.050f / 16.0f, 1e-7f);
    EXPECT_NEAR(s.camera.lens.ev100(), std::log2(256.0 / 0.008), 1e-4);  // f/16, 1/125 s, ISO 100: "sunny 16", EV 15
    Scene d = parseScene(Json::object(), "scene.json");
    EXPECT_NEAR(d.camera.lens.focalLength, 12.0f / std::tan(22.5f * float(M_PI) / 180.0f), 1e-3f);  // 45° on 24 mm: 29 mm
    EXPECT_EQ(errorOf({{"camera", {{"aperture", 0}}}}), "scene.json: camera.aperture: the f-number must be > 0");
    EXPECT_EQ(errorOf({{"camera", {{"aperture", -2}}}}), "scene.json: camera.aperture: the f-number must be > 0");
    EXPECT_EQ(errorOf({{"camera", {{"focus_distance", 0}}}}), "scene.json: camera.focus_distance: the focus distance (m) must be > 0");
    EXPECT_EQ(errorOf({{"camera", {{"shutter", -0.01}}}}), "scene.json: camera.shutter: the shutter time (s) must be >= 0");
    EXPECT_EQ(errorOf({{"camera", {{"sensor", 0}}}}), "scene.json: camera.sensor: the sensor's height (mm) must be > 0");
    EXPECT_EQ(errorOf({{"camera", {{"iso", -100}}}}), "scene.json: camera.iso: the ISO sensitivity must be > 0");
    EXPECT_EQ(errorOf({{"camera", {{"fov", 40}, {"focal_length", 35}}}}),
              "scene.json: camera.focal_length: give either fov or focal_length, not both");
    EXPECT_EQ(errorOf({{"camera", {{"focal_length", 0.01}}}}),
              "scene.json: camera.focal_length: 0.01 mm on a 24 mm sensor is a FOV of 180° (1..179)");
}

TEST(SceneFile, MissingModelFileNamesTheFile) {
    EXPECT_EQ(errorOf({{"models", {{{"path", "/nonexistent/teapot.obj"}}}}}), "/nonexistent/teapot.obj: file not found");
}

TEST(SceneFile, OverridesApplyBeforeParsing) {
    test::TempDir dir;
    std::ofstream(dir.path / "s.json") << R"({"render": {"aa": "none"}})";
    Scene s = loadScene((dir.path / "s.json").string(), {"render.aa=ssaa", "render.ssaa_factor=3", "camera.fov=30"});
    EXPECT_EQ(s.render.aa, AntiAliasing::ssaa);
    EXPECT_EQ(s.render.ssaaFactor, 3);
    EXPECT_EQ(s.camera.fov, 30.0f);
    try {
        loadScene((dir.path / "s.json").string(), {"render.nope=1"});
        FAIL();
    } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("render.nope: unknown field"), std::string::npos) << e.what(); }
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

TEST(SceneFile, ValuesBeyondFloatRangeAreOutOfRange) {
    // 1e39 is a finite double but no float: it used to become infinity and an empty image.
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"position", {1e39, 0, 0}}}}}}),
              "scene.json: models[0].position: 1e+39 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"rotation", {0, -1e39, 0}}}}}}),
              "scene.json: models[0].rotation: -1e+39 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"scale", 1e300}}}}}),
              "scene.json: models[0].scale: 1e+300 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(errorOf({{"models", {{{"shape", "box"}, {"scale", {1, 1e300, 1}}}}}}),
              "scene.json: models[0].scale: 1e+300 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(errorOf({{"camera", {{"position", {0, 0, 1e39}}}}}),
              "scene.json: camera.position: 1e+39 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(errorOf({{"lights", {{{"position", {0, 0, 1e39}}}}}}),
              "scene.json: lights[0].position: 1e+39 is out of range (a float holds at most ±3.40282e+38)");
}

TEST(SceneFile, NumberLiteralTooLargeForADoubleNamesTheFile) {
    test::TempDir dir;
    std::ofstream(dir.path / "big.json") << R"({"camera": {"fov": 1e999}})";
    std::string err = test::errorOf([&] { loadScene((dir.path / "big.json").string()); });
    EXPECT_EQ(err, (dir.path / "big.json").string() + ": malformed JSON: number overflow parsing '1e999'");
}

TEST(SceneFile, SetErrorsNameTheOverrideNotTheFile) {
    test::TempDir dir;
    fs::path file = dir.path / "s.json";
    std::ofstream(file) << R"({"models": [{"shape": "box"}], "render": {"aa": "none"}})";
    auto err = [&](const std::string& set) { return test::errorOf([&] { loadScene(file.string(), {set}); }); };
    EXPECT_EQ(err("render.aa=fxaa"), "--set: 'render.aa=fxaa': render.aa: 'fxaa' is not one of: none, ssaa, msaa");
    EXPECT_EQ(err("models.0.position=[1e39,0,0]"),
              "--set: 'models.0.position=[1e39,0,0]': models[0].position: 1e+39 is out of range (a float holds at most ±3.40282e+38)");
    EXPECT_EQ(err("camera={\"fov\":\"x\"}"), "--set: 'camera={\"fov\":\"x\"}': camera.fov: expected a number");
    EXPECT_EQ(err("render.aa=1e999"), "--set: 'render.aa=1e999': 1e999 is out of range");
    // An error elsewhere in the file is still the file's.
    std::ofstream(file) << R"({"render": {"aa": "fxaa"}})";
    EXPECT_EQ(err("camera.fov=50"), file.string() + ": render.aa: 'fxaa' is not one of: none, ssaa, msaa");
    JsonError post(file.string(), "post.bloom.intensity", "expected a number");
    EXPECT_EQ(test::errorOf([&] { rethrowAsOverride(post, file.string(), {"bloom.intensity=x"}); }),
              "--set: 'bloom.intensity=x': post.bloom.intensity: expected a number");
}

TEST(SceneFile, EachModelFileIsImportedOnceAndInstanced) {
    test::TempDir dir;
    std::ofstream(dir.path / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    Json models = Json::array();
    for (int i = 0; i < 200; ++i) models.push_back({{"path", "tri.obj"}, {"position", {i, 0, 0}}});
    models.push_back({{"path", "tri.obj"}, {"material", {{"base_color", {1, 0, 0}}}}});
    models.push_back({{"path", "./tri.obj"}, {"material", {{"base_color", {1, 0, 0}}}}});
    models.push_back({{"path", "tri.obj"}, {"material", {{"base_color", {0, 0, 1}}}}});
    Scene s = parseScene({{"models", models}}, dir.path / "scene.json");
    ASSERT_EQ(s.instances.size(), 203u);
    EXPECT_EQ(s.meshes.size(), 3u) << "one import; a copy per distinct material override";
    EXPECT_EQ(s.instances[0].mesh, s.instances[199].mesh);
    EXPECT_EQ(s.instances[200].mesh, s.instances[201].mesh) << "the same override shares its copy";
    EXPECT_NE(s.instances[200].mesh, s.instances[0].mesh);
    auto color = [&](size_t i) { return s.materials[size_t(s.meshes[size_t(s.instances[i].mesh)].material)].baseColor; };
    EXPECT_NE(color(0), glm::vec4(1, 0, 0, 1)) << "entries without an override keep the file's material";
    EXPECT_EQ(color(200), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(color(202), glm::vec4(0, 0, 1, 1));
    EXPECT_FLOAT_EQ(s.instances[7].transform[3].x, 7.0f);
}

// render.exposure was read by nothing; scenes that set it still load (a warning), and --strict
// makes that warning the usual error naming the file and the field.
TEST(SceneFile, RetiredRenderExposureLoadsWithAWarning) {
    test::TempDir dir;
    fs::path file = dir.path / "old.json";
    std::ofstream(file) << R"({"models": [{"shape": "box"}], "render": {"aa": "ssaa", "exposure": 1.5}})";
    Scene s = loadScene(file.string(), {});
    EXPECT_EQ(s.render.aa, AntiAliasing::ssaa) << "the rest of the block is read";
    log::setStrict(true);
    std::string err = test::errorOf([&] { loadScene(file.string(), {}); });
    log::setStrict(false);
    EXPECT_EQ(err, file.string() +
                       ": render.exposure: no longer used (post.tonemap.exposure sets the exposure); ignored (an error with --strict)");
}

// A camera list: "camera" first, then "cameras" in order, by name; selectCamera picks by name or
// index, and an unknown one names the file and lists the cameras.
TEST(SceneFile, CameraListPicksByNameOrIndex) {
    Json doc = {{"camera", {{"position", {0, 1, -5}}}},
                {"cameras",
                 {{{"name", "near"}, {"position", {0, 1, -2}}, {"fov", 30}},
                  {{"name", "far"}, {"position", {0, 3, -20}}, {"target", {0, 0, 5}}, {"focal_length", 85}}}}};
    Scene s = parseScene(doc, "scene.json");
    ASSERT_EQ(s.cameras.size(), 3u);
    EXPECT_EQ(s.cameras[0].name, "cam0");
    EXPECT_EQ(s.cameras[1].name, "near");
    EXPECT_EQ(s.camera.position, glm::vec3(0, 1, -5)) << "the first camera by default";
    selectCamera(s, "far");
    EXPECT_EQ(s.camera.position, glm::vec3(0, 3, -20));
    EXPECT_NEAR(s.camera.lens.focusDistance, glm::length(glm::vec3(0, -3, 25)), 1e-4f) << "each camera's lens is completed";
    EXPECT_NEAR(s.camera.fov, 2.0 * std::atan(12.0 / 85.0) * 180.0 / M_PI, 1e-3);
    selectCamera(s, "1");
    EXPECT_EQ(s.camera.fov, 30.0f);
    auto selectError = [&](const std::string& which) {
        try {
            selectCamera(s, which);
        } catch (const Error& e) { return std::string(e.what()); }
        return std::string();
    };
    EXPECT_EQ(selectError("wide"), "scene.json: --camera wide: no camera of that name (cameras: cam0, near, far)");
    EXPECT_EQ(selectError("3"), "scene.json: --camera 3: out of range, the scene has 3 camera(s): 0..2 (cam0, near, far)");
    // Only a list: its first is the camera; no camera at all: the thesis's, one of it.
    Scene only = parseScene({{"cameras", {{{"name", "a"}, {"position", {1, 2, 3}}}}}}, "scene.json");
    EXPECT_EQ(only.camera.position, glm::vec3(1, 2, 3));
    EXPECT_EQ(parseScene(Json::object(), "scene.json").cameras.size(), 1u);
}

TEST(SceneFile, CameraListErrorsNameTheirPath) {
    EXPECT_EQ(errorOf({{"cameras", Json::array()}}), "scene.json: cameras: expected a non-empty array of cameras");
    EXPECT_EQ(errorOf({{"cameras", {{{"name", "a"}}, {{"name", "a"}, {"fov", 20}}}}}),
              "scene.json: cameras[1].name: a second camera named 'a'");
    EXPECT_EQ(errorOf({{"cameras", {{{"name", "a"}, {"zoom", 2}}}}}), "scene.json: cameras[0].zoom: unknown field");
    EXPECT_EQ(errorOf({{"cameras", {{{"name", "a"}, {"near", 5}, {"far", 1}}}}}), "scene.json: cameras[0].far: must be greater than near");
}
