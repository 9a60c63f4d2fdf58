// Push constants of tonemap.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_TONEMAP_PUSH_HLSLI
#define AFTERGLOW_POST_TONEMAP_PUSH_HLSLI
#include "common/interop.hlsli"

// The values of tonemap.hlsl's OPERATOR define (post::TonemapOperator in C++ is checked
// against them).
#define OPERATOR_CLAMP 0
#define OPERATOR_EXPONENTIAL 1
#define OPERATOR_REINHARD 2
#define OPERATOR_REINHARD_EXTENDED 3
#define OPERATOR_ACES_FITTED 4
#define OPERATOR_HABLE 5
#define OPERATOR_AGX 6
#define OPERATOR_PBR_NEUTRAL 7

SHADER_INTERFACE_BEGIN
struct TonemapPush { uint2 size; float exposure; float k; float white; float gamma; uint srgb; uint autoExposure; };
SHADER_INTERFACE_END

#endif
