// Animation: tracks interpolate between keys and hold their ends; a scene file's keyframes move a
// model by time and loop; a real file's node animation (assimp-testmodels' COLLADA chain of 64
// nested boxes, each turning a full circle about its parent) turns each box by the angle the file
// keys, nested boxes by the sum; bad animation input is a one-line error naming the field.
#include "asset/animation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "asset/model_animation.h"
#include "asset/scene.h"
#include "core/error.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

// The angle (degrees) of the rotation part of a rigid transform.
float rotationDegrees(const glm::mat4& m) {
    glm::mat3 r(m);
    for (int k = 0; k < 3; ++k) r[k] = glm::normalize(r[k]);
    float c = std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0f) * 0.5f, -1.0f, 1.0f);
    return glm::degrees(std::acos(c));
}

Json keyframedBox(const Json& keyframes, bool loop = true) {
    return {{"models", {{{"shape", "box"}, {"position", {0, 0, 0}}, {"animation", {{"loop", loop}, {"keyframes", keyframes}}}}}}};
}

const char* kNestedBoxes = "/usr/share/assimp/models/Collada/anims_with_full_rotations_between_keys.DAE";

}  // namespace

TEST(Animation, TracksInterpolateBetweenKeysAndHoldTheirEnds) {
    Track t;
    t.position = {{1.0f, {0, 0, 0}}, {3.0f, {4, 0, 0}}};
    t.rotation = {{1.0f, glm::quat(1, 0, 0, 0)}, {3.0f, glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0))}};
    glm::mat4 mid = t.at(2.0f, glm::mat4(1.0f));
    EXPECT_NEAR(mid[3].x, 2.0f, 1e-5f);
    EXPECT_NEAR(rotationDegrees(mid), 45.0f, 1e-3f) << "rotations interpolate spherically";
    EXPECT_NEAR(t.at(0.0f, glm::mat4(1.0f))[3].x, 0.0f, 1e-6f) << "before the first key it holds";
    EXPECT_NEAR(t.at(9.0f, glm::mat4(1.0f))[3].x, 4.0f, 1e-6f) << "after the last key it holds";
    // A component without keys keeps the rest transform's.
    Track scaleOnly;
    scaleOnly.scale = {{0.0f, glm::vec3(2.0f)}};
    glm::mat4 rest = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
    glm::mat4 m = scaleOnly.at(0.5f, rest);
    EXPECT_EQ(glm::vec3(m[3]), glm::vec3(1, 2, 3));
    EXPECT_NEAR(glm::length(glm::vec3(m[0])), 2.0f, 1e-6f);
}

TEST(Animation, SceneKeyframesMoveAModelByTimeAndLoop) {
    Scene s = parseScene(keyframedBox({{{"time", 0}, {"position", {0, 0, 0}}},
                                       {{"time", 2}, {"position", {2, 0, 0}}, {"rotation", {0, 90, 0}}},
                                       {{"time", 4}, {"position", {2, 2, 0}}}}),
                         {});
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_FLOAT_EQ(sceneDuration(s), 4.0f);
    animateScene(s, 1.0f);
    EXPECT_NEAR(s.instances[0].transform[3].x, 1.0f, 1e-5f);
    EXPECT_NEAR(rotationDegrees(s.instances[0].transform), 90.0f, 1e-3f) << "rotation keys at 2 s only: it holds the one key";
    animateScene(s, 3.0f);
    EXPECT_NEAR(s.instances[0].transform[3].y, 1.0f, 1e-5f);
    animateScene(s, 5.0f);  // loops: as at 1 s
    EXPECT_NEAR(s.instances[0].transform[3].x, 1.0f, 1e-5f);
    EXPECT_NEAR(s.instances[0].transform[3].y, 0.0f, 1e-5f);
    Scene held = parseScene(keyframedBox({{{"time", 0}, {"position", {0, 0, 0}}}, {{"time", 2}, {"position", {2, 0, 0}}}}, false), {});
    animateScene(held, 5.0f);
    EXPECT_NEAR(held.instances[0].transform[3].x, 2.0f, 1e-5f) << "without loop the last key holds";
}

TEST(Animation, BadKeyframesAreOneLineErrorsNamingTheField) {
    EXPECT_EQ(test::errorOf([] {
                  parseScene(keyframedBox({{{"time", 1}}, {{"time", 0.5}}}), "s.json");
              }),
              "s.json: models[0].animation.keyframes[1].time: keyframe times must increase (0.5 after 1)");
    EXPECT_EQ(test::errorOf([] { parseScene(keyframedBox(Json::array()), "s.json"); }),
              "s.json: models[0].animation.keyframes: expected a non-empty array");
    EXPECT_EQ(test::errorOf([] {
                  parseScene(keyframedBox({{{"time", 0}, {"scale", 0}}}), "s.json");
              }),
              "s.json: models[0].animation.keyframes[0].scale: must be non-zero");
    Json clip = {{"models", {{{"shape", "box"}, {"animation", {{"clip", "walk"}}}}}}};
    EXPECT_EQ(test::errorOf([&] { parseScene(clip, "s.json"); }), "s.json: models[0].animation.clip: a shape has no clips");
    Json file = {{"models", {{{"path", kNestedBoxes}, {"animation", {{"clip", "walk"}}}}}}};
    EXPECT_NE(test::errorOf([&] { parseScene(file, "s.json"); }).find("no clip named 'walk' in the file; it has '"), std::string::npos);
}

TEST(Animation, ANestedFileAnimationTurnsEachBoxByTheKeyedAngle) {
    Scene s = parseScene({{"models", {{{"path", kNestedBoxes}}}}}, {});
    ASSERT_EQ(s.animations.size(), 1u) << "the file's first clip plays by default";
    const Animation& a = s.animations[0];
    EXPECT_NEAR(sceneDuration(s), 11.966667f, 1e-3f);
    // Each BoxNNN turns about Z from 1080° at 0.033 s to 1440° at 11.967 s (the file's keys);
    // the geometry sits on BoxNNN-Pivot, a child of it; Box002 is a child of Box001.
    auto partOf = [&](const std::string& node) {
        for (auto [instance, n] : a.parts)
            if (n >= 0 && a.tree->nodes[size_t(n)].name == node) return instance;
        ADD_FAILURE() << "no part on " << node;
        return size_t(0);
    };
    size_t box1 = partOf("Box001-Pivot"), box2 = partOf("Box002-Pivot");
    auto turned = [&](size_t part, float t0, float t1) {
        animateScene(s, t0);
        glm::mat4 m0 = s.instances[part].transform;
        animateScene(s, t1);
        return rotationDegrees(s.instances[part].transform * glm::inverse(m0));
    };
    const float degreesPerSecond = 360.0f / (11.966667f - 0.033333f);
    EXPECT_NEAR(turned(box1, 1.0f, 2.0f), degreesPerSecond, 0.5f);
    EXPECT_NEAR(turned(box1, 1.0f, 4.0f), 3.0f * degreesPerSecond, 0.5f);
    EXPECT_NEAR(turned(box2, 1.0f, 2.0f), 2.0f * degreesPerSecond, 0.5f) << "a child turns with its parent";
}

TEST(Animation, AChannelNamingAMissingNodeIsAnErrorNamingTheFileAndTheNode) {
    NodeTree tree;
    tree.nodes.push_back({"root", -1, glm::mat4(1.0f)});
    aiScene ai;  // frees what is attached to it
    ai.mNumAnimations = 1;
    ai.mAnimations = new aiAnimation* [1] { new aiAnimation };
    aiAnimation& an = *ai.mAnimations[0];
    an.mName = aiString(std::string("spin"));
    an.mNumChannels = 1;
    an.mChannels = new aiNodeAnim* [1] { new aiNodeAnim };
    an.mChannels[0]->mNodeName = aiString(std::string("ghost"));
    EXPECT_EQ(test::errorOf([&] { importClips(&ai, tree, "model.gltf"); }),
              "model.gltf: animation 'spin' moves a node named 'ghost', which the file does not have");
    an.mChannels[0]->mNodeName = aiString(std::string("root"));
    EXPECT_EQ(importClips(&ai, tree, "model.gltf").size(), 1u) << "a node the file has";
}
