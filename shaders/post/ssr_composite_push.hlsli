// Push constants of ssr_composite.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_SSR_COMPOSITE_PUSH_HLSLI
#define AFTERGLOW_POST_SSR_COMPOSITE_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct SsrCompositePush { uint2 size; float strength; };
SHADER_INTERFACE_END

#endif
