#pragma once
// Temporal anti-aliasing (Karis 2014, "High Quality Temporal Supersampling"; Salvi 2016, "An
// Excursion in Temporal Supersampling"): the projection moves by a Halton (2,3) sub-pixel offset
// every frame, and each output pixel blends this frame's sample into the history reprojected
// along the motion vectors. The history is bounded by the current 3×3 neighbourhood in YCoCg
// (`clamp`: its min/max box; `variance_clip`: mean ± gamma·σ, clipped toward the box's centre;
// `none`: unbounded),
// dropped where depth says the surface was hidden in the previous frame (disocclusion), and
// blended in a tone-mapped space (c / (1 + max(rgb))) so that one bright sample cannot dominate.
// With render.resolution_scale < 1 it reconstructs the output size from the render-size frames
// (temporal upscaling): each output pixel takes this frame's nearest sample, weighted by its
// distance. Ground truth: the frame supersampled 4×4 (the study's temporal comparison).
#include <glm/glm.hpp>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

// `none` bounds nothing: accumulation alone, exact on a still scene, ghosting under motion.
enum class TaaNeighbourhood { none, clamp, variance_clip };
AFTERGLOW_CHOICE(TaaNeighbourhood, "none", "clamp", "variance_clip")
enum class TaaHistoryFilter { bilinear, catmull_rom };
AFTERGLOW_CHOICE(TaaHistoryFilter, "bilinear", "catmull_rom")

struct TaaSettings {
    bool enabled = false;
    TaaNeighbourhood variant = TaaNeighbourhood::variance_clip;      // how the history is bounded
    float gamma = 1.0f;                                              // variance_clip: the box is mean ± gamma·σ (Salvi: 0.75–1.25)
    TaaHistoryFilter historyFilter = TaaHistoryFilter::catmull_rom;  // reprojected history lookup
    // The current frame's least weight: a still pixel averages its frames evenly until it holds
    // 1/min_blend of them, then blends exponentially (lower: smoother, slower to follow change).
    float minBlend = 0.1f;
    bool depthRejection = true;   // drop history where the surface was hidden the frame before
    float depthTolerance = 0.1f;  // relative distance change that counts as another surface
    int jitterSamples = 16;       // Halton (2,3) sequence length (times 1/scale² when upscaling)
    bool sharpen = false;         // a sharpening pass after the resolve (the history stays unsharpened)
    float sharpness = 0.25f;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        if (v.when(variant == TaaNeighbourhood::variance_clip)) v.field("gamma", gamma, 0.25f, 4.0f);
        v.choice("history_filter", historyFilter);
        v.field("min_blend", minBlend, 0.01f, 1.0f);
        v.field("depth_rejection", depthRejection);
        if (v.when(depthRejection)) v.field("depth_tolerance", depthTolerance, 0.001f, 10.0f);
        v.field("jitter_samples", jitterSamples, 1, 256);
        v.field("sharpen", sharpen);
        if (v.when(sharpen)) v.field("sharpness", sharpness, 0.0f, 1.0f);
    }
};

// The radical inverse of `index` in `base` (Halton 1964): 1 → 1/2, 2 → 1/4, 3 → 3/4 in base 2.
float halton(uint32_t index, uint32_t base);
// The projection's offset in frame `frame` (render pixels, each component in [-0.5, 0.5)):
// Halton (2,3) points 1..length, repeating.
glm::vec2 taaJitter(uint32_t frame, uint32_t length);

graph::ResourceId addTaa(PostContext& pc, graph::ResourceId hdr, const TaaSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect taaEffect();

}  // namespace afterglow::post
