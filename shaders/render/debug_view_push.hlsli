// Push constants of debug_view.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_RENDER_DEBUG_VIEW_PUSH_HLSLI
#define AFTERGLOW_RENDER_DEBUG_VIEW_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct DebugViewPush { uint2 size; uint mode; float depthScale; float exposure; };
SHADER_INTERFACE_END

#endif
