#pragma once
// FXAA after tone mapping (Lottes 2009): luma-based edge detection and end-of-edge search.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct FxaaSettings {
    bool enabled = true;
    float edgeThreshold = 0.125f;      // relative local contrast needed
    float edgeThresholdMin = 0.0312f;  // absolute, for dark areas
    float subpixel = 0.75f;            // amount of sub-pixel smoothing
    int searchSteps = 12;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("edge_threshold", edgeThreshold, 0.0f, 1.0f);
        v.field("edge_threshold_min", edgeThresholdMin, 0.0f, 1.0f);
        v.field("subpixel", subpixel, 0.0f, 1.0f);
        v.field("search_steps", searchSteps, 1, 32);
    }
};

graph::ResourceId addFxaa(PostContext& pc, graph::ResourceId ldr, const FxaaSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect fxaaEffect();

}  // namespace afterglow::post
