#pragma once
// Exposure (manual EV, or auto from a luminance histogram) + tone mapping + display encoding:
// the last HDR step, producing the 8-bit image.
#include <string>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct TonemapSettings {
    bool enabled = true;     // off: a plain clamp + sRGB encode (the baseline)
    std::string op = "aces_fitted";
    std::string exposureMode = "manual";  // manual | auto
    float exposure = 0.0f;   // EV: the image is scaled by 2^exposure (on top of auto exposure)
    float key = 0.18f;       // auto: the metered average maps to this (middle grey)
    float adaptationSpeed = 3.0f;  // auto: 1/s, exponential toward the target
    float minEv = -10.0f, maxEv = 16.0f;  // auto: histogram range (log2 luminance)
    float lowPercent = 10.0f, highPercent = 5.0f;  // auto: ignored darkest / brightest pixels
    float k = 0.6f;          // exponential: 1 - exp(-k c), the seed's 0.6
    float white = 4.0f;      // reinhard_extended: the input that maps to 1
    std::string encoding = "srgb";  // srgb | gamma
    float gamma = 2.2f;      // for encoding = gamma (the seed's was 1.8)

    static inline const std::vector<std::string> kOperators = {
        "clamp", "exponential", "reinhard", "reinhard_extended", "aces_fitted", "hable", "agx", "pbr_neutral"};

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("operator", op, kOperators);
        v.choice("exposure_mode", exposureMode, {"manual", "auto"});
        v.field("exposure", exposure, -20.0f, 20.0f);
        if (v.when(exposureMode == "auto")) {
            v.field("key", key, 0.001f, 10.0f);
            v.field("adaptation_speed", adaptationSpeed, 0.0f, 1000.0f);
            v.field("min_ev", minEv, -30.0f, 30.0f);
            v.field("max_ev", maxEv, -30.0f, 30.0f);
            v.field("low_percent", lowPercent, 0.0f, 49.0f);
            v.field("high_percent", highPercent, 0.0f, 49.0f);
        }
        if (v.when(op == "exponential")) v.field("k", k, 0.001f, 100.0f);
        if (v.when(op == "reinhard_extended")) v.field("white", white, 0.01f, 1e4f);
        v.choice("encoding", encoding, {"srgb", "gamma"});
        if (v.when(encoding == "gamma")) v.field("gamma", gamma, 0.1f, 10.0f);
    }
};

// Reads `hdr`, returns an RGBA8 resource holding display-encoded values. With `s.enabled` false,
// the baseline: a plain clamp and the display encoding, no exposure.
graph::ResourceId addTonemap(PostContext& pc, graph::ResourceId hdr, const TonemapSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect tonemapEffect();

}  // namespace afterglow::post
