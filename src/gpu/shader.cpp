#include "gpu/shader.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <shaderc/shaderc.hpp>

#include "core/error.h"
#include "core/file.h"
#include "core/log.h"

namespace afterglow::gpu {

namespace fs = std::filesystem;

namespace {

class Includer : public shaderc::CompileOptions::IncluderInterface {
public:
    explicit Includer(fs::path root) : root_(std::move(root)) {}
    struct Result {
        shaderc_include_result r;
        std::string name, content;
    };
    shaderc_include_result* GetInclude(const char* requested, shaderc_include_type type, const char* requesting, size_t) override {
        auto* res = new Result;
        fs::path p = type == shaderc_include_type_relative ? (root_ / requesting).parent_path() / requested : root_ / requested;
        if (!fs::exists(p)) p = root_ / requested;
        std::error_code ec;
        if (fs::exists(p, ec)) {
            res->name = fs::relative(p, root_, ec).string();
            res->content = readTextFile(p);
        } else {
            res->content = fmt::format("cannot find include file '{}'", requested);
        }
        res->r.source_name = res->name.c_str();
        res->r.source_name_length = res->name.size();
        res->r.content = res->content.c_str();
        res->r.content_length = res->content.size();
        res->r.user_data = res;
        return &res->r;
    }
    void ReleaseInclude(shaderc_include_result* data) override { delete static_cast<Result*>(data->user_data); }

private:
    fs::path root_;
};

shaderc_shader_kind kindOf(VkShaderStageFlagBits s) {
    switch (s) {
        case VK_SHADER_STAGE_VERTEX_BIT:
            return shaderc_vertex_shader;
        case VK_SHADER_STAGE_FRAGMENT_BIT:
            return shaderc_fragment_shader;
        default:
            return shaderc_compute_shader;
    }
}

// Bump when the compile options or the SPIR-V patch change, so stale cache entries are ignored.
constexpr const char* kCacheVersion = "afterglow-shader-v2";  // v2: GLSL modules are not format-patched

}  // namespace

ShaderCompiler::ShaderCompiler(fs::path root, fs::path cacheDir) : root_(std::move(root)), cacheDir_(std::move(cacheDir)) {
    if (!fs::is_directory(root_)) throw Error(root_.string(), "shader directory not found (set AFTERGLOW_SHADERS)");
}

fs::path ShaderCompiler::defaultRoot() {
    if (const char* env = std::getenv("AFTERGLOW_SHADERS")) return env;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        // build/<preset>/afterglow → <repo>/shaders
        for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
            if (fs::is_regular_file(p / "shaders/common/frame.hlsli")) return p / "shaders";
    }
    return fs::path(AFTERGLOW_SOURCE_DIR) / "shaders";
}

fs::path ShaderCompiler::defaultCacheDir() {
    if (const char* env = std::getenv("AFTERGLOW_SHADER_CACHE")) return env;
    return userCacheDir("shaders");
}

std::vector<uint32_t> ShaderCompiler::compile(const ShaderSource& src) {
    fs::path file = root_ / src.file;
    std::string text = readTextFile(file);
    if (!src.prelude.empty()) text = src.prelude + "\n#line 1\n" + text;
    shaderc::Compiler compiler;
    shaderc::CompileOptions opts;
    // GLSL (.glsl) where glslang's HLSL lacks what a shader needs: 64-bit buffer atomics (the
    // compute rasterizer). Everything else is HLSL.
    const bool glsl = file.extension() == ".glsl";
    opts.SetSourceLanguage(glsl ? shaderc_source_language_glsl : shaderc_source_language_hlsl);
    // SPIR-V 1.3: glslang 12 still emits BufferBlock for HLSL StructuredBuffers, which 1.4+ forbid.
    opts.SetTargetEnvironment(shaderc_target_env_vulkan, shaderc_env_version_vulkan_1_1);
    opts.SetTargetSpirv(shaderc_spirv_version_1_3);
    opts.SetOptimizationLevel(shaderc_optimization_level_performance);
    opts.SetIncluder(std::make_unique<Includer>(root_));
    for (auto& [k, v] : src.defines) opts.AddMacroDefinition(k, v);
    shaderc_shader_kind kind = kindOf(src.stage);

    auto pre = compiler.PreprocessGlsl(text, kind, src.file.c_str(), opts);
    if (pre.GetCompilationStatus() != shaderc_compilation_status_success)
        throw Error(src.file, fmt::format("shader preprocessing failed:\n{}", pre.GetErrorMessage()));
    std::string preText(pre.cbegin(), pre.cend());
    uint64_t key = hash64(preText);
    key = hash64(src.entry, key);
    key = hash64(fmt::format("{}|{}|{}", int(src.stage), kCacheVersion, glsl ? "glsl" : "hlsl"), key);
    for (auto& [k, v] : src.defines) key = hash64(k + "=" + v + ";", key);
    fs::path cached = cacheDir_.empty() ? fs::path() : cacheDir_ / fmt::format("{:016x}.spv", key);
    std::error_code ec;
    if (!cached.empty() && fs::exists(cached, ec)) {
        std::vector<uint8_t> bytes = readBinaryFile(cached);
        if (bytes.size() % 4 == 0 && bytes.size() >= 20) {
            std::vector<uint32_t> words(bytes.size() / 4);
            std::memcpy(words.data(), bytes.data(), bytes.size());
            if (words[0] == 0x07230203) {
                ++cacheHits;
                return words;
            }
        }
    }
    ++cacheMisses;
    auto res = compiler.CompileGlslToSpv(text, kind, src.file.c_str(), src.entry.c_str(), opts);
    if (res.GetCompilationStatus() != shaderc_compilation_status_success) {
        std::string msg = res.GetErrorMessage();
        while (!msg.empty() && msg.back() == '\n') msg.pop_back();
        throw Error(src.file, fmt::format("shader compilation failed:\n{}", msg));
    }
    std::vector<uint32_t> words(res.cbegin(), res.cend());
    if (!glsl) patchStorageImageFormats(words);  // GLSL declares its formats (or none, writeonly) itself
    if (!cached.empty()) {
        try {
            writeCacheFile(cached, std::span(reinterpret_cast<const uint8_t*>(words.data()), words.size() * 4));
        } catch (const Error& e) { log::warn("shader cache not written: {}", e.what()); }
    }
    return words;
}

void patchStorageImageFormats(std::vector<uint32_t>& spirv) {
    constexpr uint32_t OpCapability = 17, OpTypeImage = 25, CapWriteWithoutFormat = 56, DimSubpass = 6;
    if (spirv.size() < 5 || spirv[0] != 0x07230203) throw Error("spirv", "not a SPIR-V module");
    size_t lastCapability = 5;
    bool hasCap = false, patched = false;
    for (size_t i = 5; i < spirv.size();) {
        uint32_t op = spirv[i] & 0xffff, count = spirv[i] >> 16;
        if (count == 0 || i + count > spirv.size()) throw Error("spirv", "malformed SPIR-V module");
        if (op == OpCapability) {
            lastCapability = i + count;
            if (spirv[i + 1] == CapWriteWithoutFormat) hasCap = true;
        }
        if (op == OpTypeImage && count >= 9 && spirv[i + 7] == 2 && spirv[i + 3] != DimSubpass) {
            spirv[i + 8] = 0;  // ImageFormat Unknown
            patched = true;
        }
        i += count;
    }
    if (patched && !hasCap) spirv.insert(spirv.begin() + long(lastCapability), {(2u << 16) | OpCapability, CapWriteWithoutFormat});
}

}  // namespace afterglow::gpu
