#pragma once
// Exposure (manual EV, or auto from a luminance histogram) + tone mapping + display encoding:
// the last HDR step, producing the 8-bit image.
#include <string>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

// The operators, numbered as shaders/post/tonemap_push.hlsli's OPERATOR_* (tonemap.cpp checks).
enum class TonemapOperator { clamp, exponential, reinhard, reinhard_extended, aces_fitted, hable, agx, pbr_neutral };
AFTERGLOW_CHOICE(TonemapOperator, "clamp", "exponential", "reinhard", "reinhard_extended", "aces_fitted", "hable", "agx", "pbr_neutral")
// camera: from the camera's aperture, shutter and ISO (camera.aperture, .shutter, .iso), as a
// physical camera exposes a scene lit in physical units: 1 / (1.2 · 2^EV100) (Lagarde & de
// Rousiers 2014, eq. 19; Filament's physical camera).
enum class ExposureMode { manual, automatic, camera };
AFTERGLOW_CHOICE(ExposureMode, "manual", "auto", "camera")
enum class DisplayEncoding { srgb, gamma };
AFTERGLOW_CHOICE(DisplayEncoding, "srgb", "gamma")

struct TonemapSettings {
    bool enabled = true;  // off: a plain clamp + sRGB encode (the baseline)
    TonemapOperator op = TonemapOperator::aces_fitted;
    ExposureMode exposureMode = ExposureMode::manual;
    float exposure = 0.0f;  // EV: the image is scaled by 2^exposure (on top of auto or camera exposure)
    struct Auto {
        float key = 0.18f;                             // the metered average maps to this (middle grey)
        float adaptationSpeed = 3.0f;                  // 1/s, exponential toward the target
        float minEv = -10.0f, maxEv = 16.0f;           // histogram range (log2 luminance)
        float lowPercent = 10.0f, highPercent = 5.0f;  // ignored darkest / brightest pixels
    } autoExposure;
    float k = 0.6f;      // exponential: 1 - exp(-k c), the thesis's 0.6
    float white = 4.0f;  // reinhard_extended: the input that maps to 1
    DisplayEncoding encoding = DisplayEncoding::srgb;
    float gamma = 2.2f;  // for encoding = gamma (the thesis's was 1.8)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("operator", op);
        v.choice("exposure_mode", exposureMode);
        v.field("exposure", exposure, -20.0f, 20.0f);
        if (v.when(exposureMode == ExposureMode::automatic)) {
            v.field("key", autoExposure.key, 0.001f, 10.0f);
            v.field("adaptation_speed", autoExposure.adaptationSpeed, 0.0f, 1000.0f);
            v.field("min_ev", autoExposure.minEv, -30.0f, 30.0f);
            v.field("max_ev", autoExposure.maxEv, -30.0f, 30.0f);
            v.field("low_percent", autoExposure.lowPercent, 0.0f, 49.0f);
            v.field("high_percent", autoExposure.highPercent, 0.0f, 49.0f);
        }
        if (v.when(op == TonemapOperator::exponential)) v.field("k", k, 0.001f, 100.0f);
        if (v.when(op == TonemapOperator::reinhard_extended)) v.field("white", white, 0.01f, 1e4f);
        v.choice("encoding", encoding);
        if (v.when(encoding == DisplayEncoding::gamma)) v.field("gamma", gamma, 0.1f, 10.0f);
    }
};

// The scale exposure mode `camera` gives the image for a camera of this EV100.
float cameraExposureScale(float ev100);

// Reads `hdr`, returns an RGBA8 resource holding display-encoded values. With `s.enabled` false,
// the baseline: a plain clamp and the display encoding, no exposure.
graph::ResourceId addTonemap(PostContext& pc, graph::ResourceId hdr, const TonemapSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect tonemapEffect();

}  // namespace afterglow::post
