// Push constants of depth_pyramid.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_DEPTH_PYRAMID_PUSH_HLSLI
#define AFTERGLOW_POST_DEPTH_PYRAMID_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct DepthPyramidPush {
    uint2 dstSize;  // the level being written
    uint2 srcSize;  // the level it reads (level 0: the screen)
};
SHADER_INTERFACE_END

#endif
