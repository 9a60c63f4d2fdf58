// Push constants of pyramid.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_PYRAMID_PUSH_HLSLI
#define AFTERGLOW_POST_PYRAMID_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct PyramidPush {
    uint2 dstSize;  // the level being written
    uint2 srcSize;  // the level it reads (level 0: the source image)
};
SHADER_INTERFACE_END

#endif
