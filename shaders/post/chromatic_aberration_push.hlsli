// Push constants of chromatic_aberration.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_CHROMATIC_ABERRATION_PUSH_HLSLI
#define AFTERGLOW_POST_CHROMATIC_ABERRATION_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct ChromaticAberrationPush { uint2 size; float amount; uint samples; };
SHADER_INTERFACE_END

#endif
