// Push constants of bloom.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_BLOOM_PUSH_HLSLI
#define AFTERGLOW_POST_BLOOM_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct BloomPush {
    uint2 outSize;
    float2 texelA;      // 1 / size of inputA
    float2 direction;   // blur: (1,0) or (0,1), times the tap spacing in texels
    float threshold;
    float knee;         // soft-knee width (0 = hard threshold)
    float intensity;
    float scale;        // upsample: tent radius in texels of inputA; composite: 1/levels
    uint firstLevel;    // downsample: apply threshold + Karis average
    uint mode;          // composite: 0 add (gaussian), 1 lerp (pyramid)
    float dirt;         // composite: lens dirt intensity (post/lens_dirt.h)
    uint pad0, pad1, pad2;
};
SHADER_INTERFACE_END

#endif
