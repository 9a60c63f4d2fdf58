#pragma once
// Camera paths: keyframes in time, interpolated with Catmull-Rom splines (positions and targets)
// and linearly (field of view). Recorded in the viewer, rendered to frames / MP4 by `render`.
#include <filesystem>
#include <vector>

#include "asset/scene.h"

namespace afterglow {

struct CameraKeyframe {
    float time = 0.0f;  // seconds
    Camera camera;
};

struct CameraPath {
    std::vector<CameraKeyframe> keys;  // sorted by time
    float fps = 30.0f;
    float duration() const { return keys.empty() ? 0.0f : keys.back().time; }
    Camera at(float t) const;
};

CameraPath loadCameraPath(const std::filesystem::path& file);  // throws Error(file, ...)
Json cameraPathJson(const CameraPath& p);

}  // namespace afterglow
