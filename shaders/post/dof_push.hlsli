// Push constants of every depth-of-field pass (dof_*.hlsl), shared with C++ (see
// common/interop.hlsli).
#ifndef AFTERGLOW_POST_DOF_PUSH_HLSLI
#define AFTERGLOW_POST_DOF_PUSH_HLSLI
#include "common/interop.hlsli"

#define DOF_AUTOFOCUS 1u
#define DOF_HALF_RESOLUTION 2u  // the layers are at half resolution (gather, dof.half_resolution)

SHADER_INTERFACE_BEGIN
struct DofPush {
    float4 proj;        // P[0][0], P[1][1], P[2][2], P[3][2] of the (reversed-Z) projection
    float4 lens;        // radius scale (px per dioptre), focus distance (m), max radius (px), blades (0: round)
    float2 focusPoint;  // autofocus: uv of the point whose depth is in focus
    float bladeRotation;  // radians
    uint flags;         // DOF_*
    uint2 size;         // the full-resolution image
    uint2 outSize;      // this pass's output
    uint2 tiles;        // the tile grid
    uint rings;         // gather: rings of taps
    int dilation;       // tiles a circle of confusion can reach beyond its own
    float resolution;   // gather: its layers' pixels per full-resolution pixel (0.5 or 1)
    float pad0, pad1, pad2;
};
SHADER_INTERFACE_END

#define DOF_TILE 16u  // full-resolution pixels per tile side

#endif
