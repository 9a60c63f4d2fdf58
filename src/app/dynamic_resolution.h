#pragma once
// Dynamic resolution: the viewer holds a target frame time by moving render.resolution_scale
// (TAA reconstructs the output size). Frame cost grows about with the pixel count, the square of
// the scale, so after each change the scale is moved by sqrt(target / measured), measured as the
// median of a few frames once the change has settled; steps of 0.05, within [0.5, 1].
#include <vector>

namespace afterglow::view {

class DynamicResolution {
public:
    float targetMs = 0.0f;  // 0: off (the scale stays where the scene put it)
    float scale = 1.0f;
    static constexpr int kFramesPerDecision = 4;

    // One frame's time; true when the scale changed (the caller applies it to the scene).
    bool update(float frameMs);

private:
    std::vector<float> window_;
    bool settling_ = true;  // the first frame after a change builds the graph: not counted
};

}  // namespace afterglow::view
