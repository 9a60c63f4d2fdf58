// Push constants of pyramid.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_PYRAMID_PUSH_HLSLI
#define AFTERGLOW_POST_PYRAMID_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct PyramidPush {
    uint2 depthSize0;       // the depth pyramid's level 0 (padded)
    uint2 depthSourceSize;  // the depth image it is built from
    uint2 colorSize0;       // the colour pyramid's level 0 (its source's size)
    uint level;             // the first level this dispatch writes
    uint pad;
};
SHADER_INTERFACE_END

#endif
