#pragma once
// Camera-path keyframes as the viewer records them (K): times count from the first keyframe, not
// from the viewer's start, so a path recorded after minutes of looking around plays at once.
#include <string>

#include "asset/camera_path.h"

namespace afterglow::view {

class PathRecorder {
public:
    // `clock`: the viewer's time in seconds (any origin). Returns the keyframe's path time.
    float add(const Camera& c, double clock) {
        if (path.keys.empty()) origin_ = clock;
        float t = float(clock - origin_);
        path.keys.push_back({t, c});
        return t;
    }
    CameraPath path;

private:
    double origin_ = 0.0;
};

}  // namespace afterglow::view
