// Push constants of ssaa_resolve.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_SSAA_RESOLVE_PUSH_HLSLI
#define AFTERGLOW_RENDER_SSAA_RESOLVE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct SsaaResolvePush { uint2 size; uint factor; };
SHADER_INTERFACE_END

#endif
