// Push constants of planar_resolve.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_PLANAR_RESOLVE_PUSH_HLSLI
#define AFTERGLOW_RENDER_PLANAR_RESOLVE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct PlanarResolvePush {
    uint2 size;         // the camera's image (the resolve's output)
    uint2 mirrorSize;   // the mirrored view's image (level 0 of its pyramid)
    float levels;       // of the mirrored image's colour pyramid
    float coneSlope;    // the GGX lobe's cone: tangent per α (core/ggx.h kGlossyConeSlope)
    float tolerance;    // how far off the plane a surface may lie, per unit of its distance
};
SHADER_INTERFACE_END

#endif
