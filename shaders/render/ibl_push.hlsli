// Push constants of ibl_prefilter.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_IBL_PUSH_HLSLI
#define AFTERGLOW_RENDER_IBL_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct IblPrefilterPush {
    uint2 size;        // of the mip written
    float roughness;   // its roughness
    uint samples;      // GGX samples per texel
    float texelAngle;  // (2π/w)(π/h) of the source's mip 0: a texel's solid angle at the equator
    float mips;        // of the source
    float pad0, pad1;
};
SHADER_INTERFACE_END

#endif
