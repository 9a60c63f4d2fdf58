#pragma once
// Motion blur in HDR, from the velocity buffer: each pixel's motion since the previous frame
// (post::FrameInputs::velocity), scaled to the time the camera's shutter is open
// (lens.shutter × shutter_scale / params.dt of the frame's motion) and clamped to `max_radius`,
// is the streak its light is spread over, centred on where it is now. Two variants:
//  - `simple` (the baseline): each pixel averages reads along its own motion (GPU Gems 3, ch. 27);
//  - `reconstruction`: McGuire, Hennessy, Bukowski, Osman 2012, "A Reconstruction Filter for
//    Plausible Motion Blur": the longest motion of each K×K tile (K = the maximum radius) and of
//    each tile's 3×3 neighbourhood, then per pixel taps along that motion, each weighed by depth
//    (in front, behind) and by whether its own blur reaches the pixel, so that moving objects blur
//    past their silhouettes and still ones stay sharp in front of a moving background
//    (shaders/post/motion_blur_reconstruct.hlsl says how its weights depart from the paper's).
// Without a previous frame (params.hasPrevious false), with a shutter of 0 or where nothing moves
// by more than half a pixel each pixel is written unchanged. Ground truth: the accumulation of
// many renders over the shutter interval.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class MotionBlurVariant { simple, reconstruction };
AFTERGLOW_CHOICE(MotionBlurVariant, "simple", "reconstruction")

struct MotionBlurSettings {
    bool enabled = false;
    MotionBlurVariant variant = MotionBlurVariant::reconstruction;
    // Reads per pixel along the motion (reconstruction: (samples - 1) / 2 on each side and the
    // pixel itself). Fewer than the streak's length in pixels turn into noise, jittered per pixel.
    int samples = 15;
    // The longest half-streak as a fraction of the image height (the look does not change with the
    // resolution); reconstruction's tiles are that many pixels square (at least 1).
    float maxRadius = 0.05f;
    float shutterScale = 1.0f;  // multiplies the camera's shutter time; 0: no blur

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("samples", samples, 4, 64);
        v.field("max_radius", maxRadius, kMinRadius, 0.25f);
        v.field("shutter_scale", shutterScale, 0.0f, 16.0f);
    }

    // max_radius's lower bound: reconstruction's tile images are allocated for it, so that moving
    // the radius never changes the graph (a larger radius uses fewer of their texels).
    static constexpr float kMinRadius = 0.01f;
};

// The tile size (pixels) of `maxRadius` at an image `height` pixels high: ceil(radius), at least 1.
uint32_t motionBlurTileSize(float maxRadius, uint32_t height);

graph::ResourceId addMotionBlur(PostContext& pc, graph::ResourceId hdr, const MotionBlurSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect motionBlurEffect();

}  // namespace afterglow::post
