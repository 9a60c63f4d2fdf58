// HLSL's type names as GLSL spells them, so the structs the CPU shares with the HLSL shaders
// (common/scene_data.hlsli, render/visibility_data.hlsli; see common/interop.hlsli) compile in
// GLSL sources too: one definition of each layout for C++, HLSL and GLSL.
#ifndef AFTERGLOW_HLSL_TYPES_GLSL
#define AFTERGLOW_HLSL_TYPES_GLSL
#define float2 vec2
#define float3 vec3
#define float4 vec4
#define float4x4 mat4
#define uint2 uvec2
#define uint4 uvec4
#define static
#endif
