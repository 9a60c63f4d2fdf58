// Push constants of lens_flare.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_LENS_FLARE_PUSH_HLSLI
#define AFTERGLOW_POST_LENS_FLARE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct LensFlarePush {
    uint2 outSize;
    float2 lightUv;
    float lightDepth;   // reversed Z; 0 = at infinity (directional)
    float inFront;      // 1 if the light is in front of the camera
    float intensity;
    float step;         // sprites: spacing along the line; screen: ghost spacing
    float4 lightColor;  // rgb
    uint ghosts;
    float size;         // sprites: ghost size (fraction of viewport height); screen: halo width
    float threshold;    // screen: bright-pass threshold
    float distortion;   // screen: chromatic aberration (texels)
    float aspect;       // width / height
    float pad0;         // keeps projZ 8-byte aligned, as on the C++ side
    float2 projZ;       // P[2][2], P[3][2]: reversed-Z depth -> view z
    float occlusionBias; // geometry this close in front of the light (its own lamp) does not hide it
    float blurX, blurY;  // screen: the blur pass's direction (one texel along x or y)
    float dirt;          // screen composite: lens dirt intensity (post/lens_dirt.h)
};
SHADER_INTERFACE_END

#endif
