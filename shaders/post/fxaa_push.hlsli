// Push constants of fxaa.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_FXAA_PUSH_HLSLI
#define AFTERGLOW_POST_FXAA_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct FxaaPush { uint2 size; float edgeThreshold; float edgeThresholdMin; float subpixel; uint searchSteps; };
SHADER_INTERFACE_END

#endif
