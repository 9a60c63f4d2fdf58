// Push constants of shadow.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_SHADOW_PUSH_HLSLI
#define AFTERGLOW_RENDER_SHADOW_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct ShadowPush { float4x4 lightClipFromModel; };
SHADER_INTERFACE_END

#endif
