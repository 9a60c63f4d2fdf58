#pragma once
// Lens flare: `sprites` (the thesis's ghosts along the light→centre line, occlusion-tested against
// the depth buffer) or `screen` (Chapman 2017 pseudo lens flare from the image's bright parts).
#include <string>

#include "post/effect.h"
#include "post/lens_dirt.h"
#include "post/registry.h"

namespace afterglow::post {

enum class LensFlareVariant { sprites, screen };
AFTERGLOW_CHOICE(LensFlareVariant, "sprites", "screen")

struct LensFlareSettings {
    bool enabled = true;
    LensFlareVariant variant = LensFlareVariant::sprites;
    float intensity = 0.3f;
    int ghosts = 6;
    float step = 0.4f;   // sprites: spacing along the light→centre vector; screen: ghost spacing
    float size = 0.05f;  // sprites: ghost radius (fraction of viewport height); screen: halo width
    struct Screen {
        float threshold = 2.0f;   // bright-pass threshold (HDR)
        float distortion = 4.0f;  // chromatic aberration in texels
    } screen;
    struct Sprites {
        float occlusionBias = 0.5f;  // geometry within this distance in front of the light (its lamp) doesn't hide it
    } sprites;
    LensDirt dirt;  // screen: the flare's light × (1 + dirt_intensity × dirt)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("intensity", intensity, 0.0f, 100.0f);
        v.field("ghosts", ghosts, 0, 16);
        v.field("step", step, 0.0f, 4.0f);
        v.field("size", size, 0.0f, 1.0f);
        if (v.when(variant == LensFlareVariant::screen)) v.field("threshold", screen.threshold, 0.0f, 1e4f);
        if (v.when(variant == LensFlareVariant::screen)) v.field("distortion", screen.distortion, 0.0f, 64.0f);
        if (v.when(variant == LensFlareVariant::sprites)) v.field("occlusion_bias", sprites.occlusionBias, 0.0f, 1e4f);
        if (v.when(variant == LensFlareVariant::screen)) dirt.visit(v);
    }
};

graph::ResourceId addLensFlare(PostContext& pc, graph::ResourceId hdr, const LensFlareSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect lensFlareEffect();

}  // namespace afterglow::post
