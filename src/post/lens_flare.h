#pragma once
// Lens flare: `sprites` (the seed's ghosts along the light→centre line, occlusion-tested against
// the depth buffer) or `screen` (Chapman 2017 pseudo lens flare from the image's bright parts).
#include <string>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct LensFlareSettings {
    bool enabled = true;
    std::string variant = "sprites";
    float intensity = 0.3f;
    int ghosts = 6;
    float step = 0.4f;        // sprites: spacing along the light→centre vector; screen: ghost spacing
    float size = 0.05f;       // sprites: ghost radius (fraction of viewport height); screen: halo width
    float threshold = 2.0f;   // screen: bright-pass threshold (HDR)
    float distortion = 4.0f;  // screen: chromatic aberration in texels
    float occlusionBias = 0.5f;  // sprites: geometry within this distance in front of the light (its lamp) doesn't hide it

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant, {"sprites", "screen"});
        v.field("intensity", intensity, 0.0f, 100.0f);
        v.field("ghosts", ghosts, 0, 16);
        v.field("step", step, 0.0f, 4.0f);
        v.field("size", size, 0.0f, 1.0f);
        if (v.when(variant == "screen")) v.field("threshold", threshold, 0.0f, 1e4f);
        if (v.when(variant == "screen")) v.field("distortion", distortion, 0.0f, 64.0f);
        if (v.when(variant == "sprites")) v.field("occlusion_bias", occlusionBias, 0.0f, 1e4f);
    }
};

graph::ResourceId addLensFlare(PostContext& pc, graph::ResourceId hdr, const LensFlareSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect lensFlareEffect();

}  // namespace afterglow::post
