// Push constants of copy.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_BENCH_COPY_PUSH_HLSLI
#define AFTERGLOW_BENCH_COPY_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct CopyPush { uint2 size; };
SHADER_INTERFACE_END

#endif
