// Push constants of fog.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_FOG_PUSH_HLSLI
#define AFTERGLOW_POST_FOG_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct FogPush {
    float4 proj;      // P[0][0], P[1][1], P[2][2], P[3][2] of the (reversed-Z) projection
    float4 invView0;  // rows of the view→world rotation; w: the camera's world position
    float4 invView1;
    float4 invView2;
    float4 fog;       // density, height falloff, height, 1 - max opacity
    float4 color;     // rgb: the fog's colour (constant mode, or the sky colour without a map); w: 1 = sample the map
    float4 env;       // intensity, rotation, mip, sky distance (0: the sky is not fogged)
    uint2 size;
    float start;
    float pad;
};
SHADER_INTERFACE_END

#endif
