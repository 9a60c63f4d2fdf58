// One definition of the structs the CPU writes and the shaders read (push constants, uniform
// and storage buffer elements): the *_push.hlsli and scene_data.hlsli headers compile as HLSL
// and, included from C++ (the shaders/ directory is on its include path), as C++ structs in
// afterglow::shader with glm types. Pipeline creation checks each push-constant struct's size
// against the shader's block (gpu/reflection.h).
//
// Layout rule for these structs: no float3 (glm's is 12 bytes with 4-byte alignment, HLSL's
// alignment differs by layout), each float2 at a multiple of 8 bytes and each float4/float4x4
// at a multiple of 16, so that C++'s natural layout and the shader's agree member by member.
#ifndef AFTERGLOW_INTEROP_HLSLI
#define AFTERGLOW_INTEROP_HLSLI

#ifdef __cplusplus
#include <glm/glm.hpp>

#include <cstdint>
namespace afterglow::shader {
using uint = uint32_t;
using uint2 = glm::uvec2;
using uint4 = glm::uvec4;
using float2 = glm::vec2;
using float4 = glm::vec4;
using float4x4 = glm::mat4;
}  // namespace afterglow::shader
#define SHADER_INTERFACE_BEGIN namespace afterglow::shader {
#define SHADER_INTERFACE_END }
#else
#define SHADER_INTERFACE_BEGIN
#define SHADER_INTERFACE_END
#endif

#endif
