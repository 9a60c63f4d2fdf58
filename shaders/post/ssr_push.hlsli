// Push constants of ssr.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_SSR_PUSH_HLSLI
#define AFTERGLOW_POST_SSR_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct SsrPush {
    float4 proj;        // P[0][0], P[1][1], P[2][2], P[3][2] of the (reversed-Z) projection
    // Rows of the view→world rotation; their w (the push block is full at 128 bytes):
    float4 invView0;    // w: colour pyramid levels (GLOSSY)
    float4 invView1;    // w: the glossy cone's slope per α (post/ssr.h kGlossyConeSlope)
    float4 invView2;    // w: depth pyramid levels (hiz)
    float4 env;         // intensity, rotation, mip count, flags (1 = has map)
    float4 envColor;
    uint2 size;
    uint maxSteps;
    float stride;       // linear: step in view units; dda: pixels per step
    float thickness;
    float maxDistance;
    float jitter;
    uint refine;
};
SHADER_INTERFACE_END

#endif
