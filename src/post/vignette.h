#pragma once
// Vignette: the corners darkened (or tinted) by a radial falloff, on display values. A per-pixel
// effect: the chain fuses it with its pointwise neighbours (grading, film grain) into one pass.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct VignetteSettings {
    bool enabled = false;
    // Distances run from the centre (0) to the corners (1), measured in a space between the
    // frame's own shape (roundness 0: an ellipse through the corners) and a circle in pixels
    // (roundness 1), as Filament's vignette options describe theirs.
    float midPoint = 0.5f;   // where the darkening starts
    float feather = 0.5f;    // how far beyond midPoint it reaches its full amount
    float roundness = 1.0f;  // 0: follows the frame, 1: a circle
    float intensity = 0.5f;  // the amount at the corners (1: all the way to `color`)
    glm::vec3 color{0.0f};   // what the corners blend toward (display values)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("mid_point", midPoint, 0.0f, 1.0f);
        v.field("feather", feather, 0.01f, 1.0f);
        v.field("roundness", roundness, 0.0f, 1.0f);
        v.field("intensity", intensity, 0.0f, 1.0f);
        v.field("color", color);
    }
};

// The registry entry (post/registry.cpp lists it).
Effect vignetteEffect();

}  // namespace afterglow::post
