#pragma once
// What a shader module declares, read from its SPIR-V (spirv-cross's reflection): the descriptor
// bindings of set 0 and the size of the push-constant block. Pipelines take their layouts from
// here, so the C++ side never lists bindings; the one thing C++ still states, the size of the
// push-constant struct it fills, is checked against the shader when the pipeline is created.
#include <cstdint>
#include <string>
#include <vector>

#include "gpu/vk.h"

namespace afterglow::gpu {

// A binding index the shader does not use.
inline constexpr VkDescriptorType kUnusedBinding = VK_DESCRIPTOR_TYPE_MAX_ENUM;

struct ShaderInterface {
    std::vector<VkDescriptorType> bindings;  // by binding index of set 0; kUnusedBinding for a gap
    uint32_t pushBytes = 0;                  // declared size of the push-constant block, 0 = none
};

// `name` ("post/bloom.hlsl:blur") prefixes every error.
ShaderInterface reflectShader(const std::vector<uint32_t>& spirv, const std::string& name);

// Adds `b` (another stage of one pipeline) to `a`; a binding both declare must agree.
void mergeInterface(ShaderInterface& a, const ShaderInterface& b, const std::string& name);

// Throws "<name>: push constants: C++ fills N bytes, the shader declares M" unless they agree.
void checkPushBytes(const ShaderInterface& s, uint32_t cppBytes, const std::string& name);

// "sampled image", "storage buffer", … for messages.
const char* descriptorName(VkDescriptorType t);

}  // namespace afterglow::gpu
