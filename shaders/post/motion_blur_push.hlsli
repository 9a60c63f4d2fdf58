// Push constants of motion_blur_tiles.hlsl, motion_blur_reconstruct.hlsl and
// motion_blur_simple.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_MOTION_BLUR_PUSH_HLSLI
#define AFTERGLOW_POST_MOTION_BLUR_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct MotionBlurPush {
    uint2 size;       // the image, pixels
    uint2 tiles;      // tiles in use, ceil(size / tileSize) (the tile images may be larger)
    float2 toPixels;  // velocity (UV per frame) -> half the motion while the shutter is open, pixels
    float2 depth;     // P22, P32 of the reversed-Z projection: distance = P32 / (depth + P22)
    float maxRadius;  // pixels: the longest half-motion (the paper's k)
    uint tileSize;    // pixels, ceil(maxRadius) and at least 1
    uint samples;     // reads per pixel along the motion
    uint frame;       // the frame index: the jitter changes every frame
};
SHADER_INTERFACE_END

#endif
