// Push constants of exposure.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_EXPOSURE_PUSH_HLSLI
#define AFTERGLOW_POST_EXPOSURE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct ExposurePush { uint2 size; float minEv; float maxEv; float lowFraction; float highFraction; float key; float speed; float dt; };
SHADER_INTERFACE_END

#endif
