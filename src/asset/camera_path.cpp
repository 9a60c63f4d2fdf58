#include "asset/camera_path.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/file.h"

namespace afterglow {

namespace {

glm::vec3 catmullRom(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3, float t) {
    float t2 = t * t, t3 = t2 * t;
    return 0.5f * ((2.0f * p1) + (-p0 + p2) * t + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * t2 + (-p0 + 3.0f * p1 - 3.0f * p2 + p3) * t3);
}

}  // namespace

Camera CameraPath::at(float t) const {
    if (keys.empty()) return Camera{};
    if (t <= keys.front().time || keys.size() == 1) return keys.front().camera;
    if (t >= keys.back().time) return keys.back().camera;
    size_t i = 0;
    while (i + 1 < keys.size() && keys[i + 1].time <= t) ++i;
    const CameraKeyframe& a = keys[i];
    const CameraKeyframe& b = keys[i + 1];
    const CameraKeyframe& prev = keys[i == 0 ? 0 : i - 1];
    const CameraKeyframe& next = keys[std::min(i + 2, keys.size() - 1)];
    float u = (t - a.time) / std::max(b.time - a.time, 1e-6f);
    Camera c = a.camera;
    c.position = catmullRom(prev.camera.position, a.camera.position, b.camera.position, next.camera.position, u);
    c.target = catmullRom(prev.camera.target, a.camera.target, b.camera.target, next.camera.target, u);
    c.fov = a.camera.fov + (b.camera.fov - a.camera.fov) * u;
    return c;
}

CameraPath loadCameraPath(const std::filesystem::path& file) {
    Json doc = Json::parse(readTextFile(file), nullptr, false);
    if (doc.is_discarded()) throw Error(file.string(), "malformed JSON");
    JsonObject root(doc, "", file.string());
    CameraPath p;
    root.read("fps", p.fps, 1.0f, 240.0f);
    const Json* keys = root.find("keyframes");
    root.finish();
    if (!keys || !keys->is_array() || keys->empty()) root.fail("keyframes", "expected a non-empty array");
    for (size_t i = 0; i < keys->size(); ++i) {
        JsonObject k((*keys)[i], fmt::format("keyframes[{}]", i), file.string());
        CameraKeyframe kf;
        if (!k.read("time", kf.time, 0.0f, 1e6f)) k.fail("time", "required");
        if (!k.read("position", kf.camera.position)) k.fail("position", "required");
        if (!k.read("target", kf.camera.target)) k.fail("target", "required");
        k.read("fov", kf.camera.fov, 1.0f, 179.0f);
        k.finish();
        if (!p.keys.empty() && kf.time <= p.keys.back().time) k.fail("time", "keyframe times must increase");
        p.keys.push_back(kf);
    }
    return p;
}

Json cameraPathJson(const CameraPath& p) {
    Json keys = Json::array();
    for (const CameraKeyframe& k : p.keys)
        keys.push_back({{"time", k.time},
                        {"position", {k.camera.position.x, k.camera.position.y, k.camera.position.z}},
                        {"target", {k.camera.target.x, k.camera.target.y, k.camera.target.z}},
                        {"fov", k.camera.fov}});
    return {{"fps", p.fps}, {"keyframes", keys}};
}

}  // namespace afterglow
