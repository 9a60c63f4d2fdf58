#pragma once
// Bloom: `gaussian` (the seed's bright pass + separable 9-tap Gaussian, added) or `pyramid`
// (Jimenez 2014 downsample/upsample chain, blended in HDR).
#include <string>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct BloomSettings {
    bool enabled = true;
    std::string variant = "pyramid";
    float threshold = 1.0f;   // gaussian: luminance threshold (the seed's 0.7 on LDR); pyramid: soft-knee start
    float knee = 0.5f;        // pyramid: soft-knee width (0 = hard)
    float intensity = 0.08f;  // pyramid: blend factor; gaussian: added weight (the seed's 1)
    int levels = 6;           // pyramid: number of half-resolution levels
    float radius = 1.0f;      // pyramid: upsample tent radius (texels); gaussian: tap spacing (texels)
    int iterations = 2;       // gaussian: H+V blur repeats (widen the radius)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant, {"gaussian", "pyramid"});
        v.field("threshold", threshold, 0.0f, 1e4f);
        if (v.when(variant == "pyramid")) v.field("knee", knee, 0.0f, 1e4f);
        v.field("intensity", intensity, 0.0f, 100.0f);
        if (v.when(variant == "pyramid")) v.field("levels", levels, 1, 12);
        v.field("radius", radius, 0.0f, 16.0f);
        if (v.when(variant == "gaussian")) v.field("iterations", iterations, 1, 64);
    }
};

graph::ResourceId addBloom(PostContext& pc, graph::ResourceId hdr, const BloomSettings& s);

// The `gaussian` settings whose halo has the same RMS width as `pyramid`'s, for comparing the two
// at a matched radius (same threshold and intensity; see the constant's comment for its origin).
BloomSettings matchedGaussian(const BloomSettings& pyramid);

// The registry entry (post/registry.cpp lists it).
Effect bloomEffect();

}  // namespace afterglow::post
