#pragma once
// Depth of field in HDR: what a lens of the camera's aperture, focused at its focus distance,
// does to the image. Every pixel's circle of confusion comes from the thin-lens model (below);
// pixels behind the focus plane (the far field) and in front of it (the near field) are blurred
// as separate layers, so an in-focus object never bleeds onto the blurred background behind it
// while a blurred foreground does spread over what is behind it, as a real lens shows.
//
//   gaussian  the baseline: the two layers, each a separable Gaussian whose width each pixel's
//             own circle of confusion sets (scattered as a gather), at full resolution.
//   gather    after Jimenez 2014 ("Next Generation Post Processing in Call of Duty: Advanced
//             Warfare"): tiles of the largest circle of confusion (dilated), a gather of rings of
//             taps shaped by the aperture's blades at half (default) or full resolution, a fill
//             pass that closes the gaps between taps, a full-resolution composite.
//
// Circle of confusion: a lens of aperture diameter A focused at distance S images a point at
// view depth d as a disk of diameter c = A·v·|1/S − 1/d| on the image plane at distance v behind
// it. In pixels of an image H tall with vertical FOV θ, v·(pixels per unit) = H / (2 tan(θ/2)),
// so c_px = A·|1/S − 1/d|·H·|P11|/2. This is exactly the blur of the accumulation reference
// (the camera moved over the aperture disk with the view sheared to keep the focus plane), and
// the textbook c = A·f·|d − S| / (d·(S − f)) when the FOV is the focal length's on the sensor
// seen from v (the two differ by (S − f)/S, 0.3% at 10 m with 29 mm).
//
// Ground truth in the study: the average, in HDR, of many renders with the camera position
// sampled over the aperture disk (app/lens_study.h).
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class DofVariant { gaussian, gather };
AFTERGLOW_CHOICE(DofVariant, "gaussian", "gather")

struct DofSettings {
    bool enabled = false;
    DofVariant variant = DofVariant::gather;
    float aperture = 0.0f;       // f-number; 0: the camera's (camera.aperture)
    float focusDistance = 0.0f;  // metres; 0: the camera's (camera.focus_distance)
    // Focus on the depth under a point of the image (uv, 0..1, +y down) instead of the distance.
    bool autofocus = false;
    float focusX = 0.5f, focusY = 0.5f;
    // The largest blur radius, as a fraction of the image height (resolution-independent);
    // larger circles of confusion are clamped to it.
    float maxRadius = 0.025f;
    bool halfResolution = true;  // gather: at half resolution (¼ of the taps; blurs small circles more)
    int rings = 4;               // gather: rings of taps, 1 + 4·rings·(rings + 1) taps (81 at 4)
    int blades = 0;              // gather: the aperture's blades (0: round, 3..12: a polygon)
    float bladeRotation = 0.0f;  // gather: degrees

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("aperture", aperture, 0.0f, 1e4f);
        v.field("focus_distance", focusDistance, 0.0f, 1e9f);
        v.field("autofocus", autofocus);
        if (v.when(autofocus)) {
            v.field("focus_x", focusX, 0.0f, 1.0f);
            v.field("focus_y", focusY, 0.0f, 1.0f);
        }
        v.field("max_radius", maxRadius, 0.0f, 0.2f);
        if (v.when(variant == DofVariant::gather)) {
            v.field("half_resolution", halfResolution);
            v.field("rings", rings, 1, 8);
            v.field("blades", blades, 0, 12);
            if (v.when(blades >= 3)) v.field("blade_rotation", bladeRotation, -360.0f, 360.0f);
        }
    }
};

// The circle of confusion of one frame: radius in pixels = scale · (1/S − 1/d), signed (far > 0),
// clamped to ±maxRadius.
struct CircleOfConfusion {
    float scale = 0.0f;                   // A·H·|P11|/4: pixels of radius per dioptre
    float focusDistance = 10.0f;          // S, metres (before autofocus)
    float maxRadius = 0.0f;               // pixels
    float radius(float viewDepth) const;  // at view depth d (metres; infinite: the sky)
};
CircleOfConfusion circleOfConfusion(const FrameInputs& f, const DofSettings& s);

graph::ResourceId addDof(PostContext& pc, graph::ResourceId hdr, const DofSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect dofEffect();

}  // namespace afterglow::post
