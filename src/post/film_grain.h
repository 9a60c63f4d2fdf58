#pragma once
// Film grain: luminance-dependent noise on display values, the same for the same frame index
// (reproducible renders, tests and studies) and different from frame to frame when animated. A
// per-pixel effect: the chain fuses it with its pointwise neighbours into one pass.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct FilmGrainSettings {
    bool enabled = false;
    float intensity = 0.025f;  // standard deviation of the grain at mid grey, in display units (0..1)
    float size = 1.5f;         // grain size in pixels (the noise's cell; 1 = one value per pixel)
    // How much the grain follows the pixel's luma: 0 the same everywhere, 1 strongest at mid grey
    // and none at black and white (where film's grain is least visible and a clamp would bias it).
    float response = 0.8f;
    bool colored = false;  // three independent grains instead of one for all channels
    bool animated = true;  // off: the same grain every frame
    int seed = 0;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("intensity", intensity, 0.0f, 1.0f);
        v.field("size", size, 1.0f, 16.0f);
        v.field("response", response, 0.0f, 1.0f);
        v.field("colored", colored);
        v.field("animated", animated);
        v.field("seed", seed, 0, 1 << 20);
    }
};

// The registry entry (post/registry.cpp lists it).
Effect filmGrainEffect();

}  // namespace afterglow::post
