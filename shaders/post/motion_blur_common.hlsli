// What the motion blur passes share (post/motion_blur.h): a pixel's motion while the shutter is
// open and the per-pixel jitter. Include after the push constants' declaration (`pc`).
#ifndef AFTERGLOW_POST_MOTION_BLUR_COMMON_HLSLI
#define AFTERGLOW_POST_MOTION_BLUR_COMMON_HLSLI

// Half the pixel's motion during the exposure, in pixels, its length clamped to the maximum
// radius: the blur of a pixel spans ±this about it (McGuire et al. 2012's V[X]). `velocityUv` is
// the motion since the previous frame; pc.toPixels holds the image size, shutter / dt and ½.
float2 halfMotion(float2 velocityUv) {
    float2 v = velocityUv * pc.toPixels;
    float len = length(v);
    return len > pc.maxRadius ? v * (pc.maxRadius / len) : v;
}

// A uniform number in [0, 1) per pixel and frame (PCG hash, Jarzynski & Olano 2020): the taps'
// offset along the motion, so that too few taps give noise instead of bands.
float jitter(uint2 p, uint frame) {
    uint h = p.x * 1973u + p.y * 9277u + frame * 26699u;
    h = h * 747796405u + 2891336453u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return float(h >> 8) * (1.0 / 16777216.0);
}

#endif
