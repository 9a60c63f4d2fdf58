// Push constants of pointwise.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_POINTWISE_PUSH_HLSLI
#define AFTERGLOW_POST_POINTWISE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct PointwisePush { uint2 size; uint frame; uint pad; };
SHADER_INTERFACE_END

#endif
