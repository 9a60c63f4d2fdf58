// Push constants of gbuffer.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_GBUFFER_PUSH_HLSLI
#define AFTERGLOW_RENDER_GBUFFER_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct GBufferPush { uint instance; uint material; };
SHADER_INTERFACE_END

#endif
