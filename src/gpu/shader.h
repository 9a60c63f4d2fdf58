#pragma once
// HLSL → SPIR-V at run time with shaderc: `#include` resolved against the shader root
// (e.g. "common/brdf.hlsli"), errors reported as file:line, and an on-disk cache keyed by a
// hash of the preprocessed source, entry point, stage and defines.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "gpu/vk.h"

namespace afterglow::gpu {

struct ShaderSource {
    std::string file;  // relative to the shader root, e.g. "render/lighting.hlsl"
    std::string entry = "main";
    VkShaderStageFlagBits stage = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<std::pair<std::string, std::string>> defines;
    // Text compiled before the file (the chain's fused passes: which steps to include and call);
    // the file's own lines keep their numbers in messages.
    std::string prelude;
};

class ShaderCompiler {
public:
    // cacheDir empty = no disk cache.
    ShaderCompiler(std::filesystem::path root, std::filesystem::path cacheDir);
    std::vector<uint32_t> compile(const ShaderSource& src);
    const std::filesystem::path& root() const { return root_; }
    // The shader root: $AFTERGLOW_SHADERS, else shaders/ beside the executable's repository,
    // else the source tree this was built from.
    static std::filesystem::path defaultRoot();
    static std::filesystem::path defaultCacheDir();
    int cacheHits = 0, cacheMisses = 0;

private:
    std::filesystem::path root_, cacheDir_;
};

// glslang 12 declares every HLSL RWTexture as Rgba32f; we write storage images only (inputs are
// read as sampled textures), so set their format to Unknown and declare
// StorageImageWriteWithoutFormat: one SPIR-V module then fits any storage image format.
void patchStorageImageFormats(std::vector<uint32_t>& spirv);

}  // namespace afterglow::gpu
