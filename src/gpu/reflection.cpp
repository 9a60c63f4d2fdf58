#include "gpu/reflection.h"

#include <fmt/format.h>
#include <spirv_cross/spirv_cross_c.h>

#include <memory>

#include "core/error.h"

namespace afterglow::gpu {

namespace {

// One spirv-cross context per reflection; it owns everything the C API hands out.
struct Reflector {
    spvc_context ctx = nullptr;
    spvc_compiler compiler = nullptr;
    spvc_resources resources = nullptr;
    std::string name;

    Reflector(const std::vector<uint32_t>& spirv, std::string n) : name(std::move(n)) {
        spvc_parsed_ir ir = nullptr;
        if (spvc_context_create(&ctx) != SPVC_SUCCESS) throw Error(name, "cannot create a SPIR-V reflection context");
        if (spvc_context_parse_spirv(ctx, spirv.data(), spirv.size(), &ir) != SPVC_SUCCESS ||
            spvc_context_create_compiler(ctx, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler) != SPVC_SUCCESS ||
            spvc_compiler_create_shader_resources(compiler, &resources) != SPVC_SUCCESS)
            fail("cannot reflect the SPIR-V");
    }
    ~Reflector() { spvc_context_destroy(ctx); }
    Reflector(const Reflector&) = delete;
    Reflector& operator=(const Reflector&) = delete;

    [[noreturn]] void fail(const std::string& what) const {
        const char* detail = ctx ? spvc_context_get_last_error_string(ctx) : "";
        throw Error(name, what + (detail && *detail ? std::string(": ") + detail : std::string()));
    }

    std::pair<const spvc_reflected_resource*, size_t> list(spvc_resource_type t) const {
        const spvc_reflected_resource* r = nullptr;
        size_t n = 0;
        if (spvc_resources_get_resource_list_for_type(resources, t, &r, &n) != SPVC_SUCCESS) fail("cannot list resources");
        return {r, n};
    }

    // A buffer texture is a separate image to spirv-cross, a texel buffer to Vulkan.
    VkDescriptorType typeOf(spvc_resource_type t, const spvc_reflected_resource& r) const {
        switch (t) {
            case SPVC_RESOURCE_TYPE_UNIFORM_BUFFER:
                return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
            case SPVC_RESOURCE_TYPE_STORAGE_BUFFER:
                return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            case SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS:
                return VK_DESCRIPTOR_TYPE_SAMPLER;
            case SPVC_RESOURCE_TYPE_SAMPLED_IMAGE:
                return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            case SPVC_RESOURCE_TYPE_STORAGE_IMAGE:
            case SPVC_RESOURCE_TYPE_SEPARATE_IMAGE: {
                bool buffer = spvc_type_get_image_dimension(spvc_compiler_get_type_handle(compiler, r.type_id)) == SpvDimBuffer;
                if (t == SPVC_RESOURCE_TYPE_STORAGE_IMAGE)
                    return buffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
                return buffer ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
            }
            default:
                fail(fmt::format("resource '{}' is of a kind pipelines here do not bind", r.name));
        }
    }
};

}  // namespace

ShaderInterface reflectShader(const std::vector<uint32_t>& spirv, const std::string& name) {
    Reflector r(spirv, name);
    ShaderInterface out;
    for (spvc_resource_type t :
         {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, SPVC_RESOURCE_TYPE_STORAGE_BUFFER, SPVC_RESOURCE_TYPE_STORAGE_IMAGE,
          SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS}) {
        auto [list, n] = r.list(t);
        for (size_t i = 0; i < n; ++i) {
            unsigned set = spvc_compiler_get_decoration(r.compiler, list[i].id, SpvDecorationDescriptorSet);
            unsigned binding = spvc_compiler_get_decoration(r.compiler, list[i].id, SpvDecorationBinding);
            if (set != 0) r.fail(fmt::format("'{}' is in descriptor set {}; pipelines here push set 0 only", list[i].name, set));
            if (spvc_type_get_num_array_dimensions(spvc_compiler_get_type_handle(r.compiler, list[i].type_id)) != 0)
                r.fail(fmt::format("'{}' is an array; pipelines here bind one descriptor per binding", list[i].name));
            if (binding >= out.bindings.size()) out.bindings.resize(binding + 1, kUnusedBinding);
            VkDescriptorType type = r.typeOf(t, list[i]);
            if (out.bindings[binding] != kUnusedBinding && out.bindings[binding] != type)
                r.fail(fmt::format("binding {} is declared twice with different types", binding));
            out.bindings[binding] = type;
        }
    }
    auto [push, n] = r.list(SPVC_RESOURCE_TYPE_PUSH_CONSTANT);
    if (n > 0) {
        size_t bytes = 0;
        if (spvc_compiler_get_declared_struct_size(r.compiler, spvc_compiler_get_type_handle(r.compiler, push[0].base_type_id), &bytes) !=
            SPVC_SUCCESS)
            r.fail("cannot size the push-constant block");
        out.pushBytes = uint32_t(bytes);
    }
    return out;
}

void mergeInterface(ShaderInterface& a, const ShaderInterface& b, const std::string& name) {
    if (b.bindings.size() > a.bindings.size()) a.bindings.resize(b.bindings.size(), kUnusedBinding);
    for (size_t i = 0; i < b.bindings.size(); ++i) {
        if (b.bindings[i] == kUnusedBinding) continue;
        if (a.bindings[i] != kUnusedBinding && a.bindings[i] != b.bindings[i])
            throw Error(name, fmt::format("binding {} is a {} in one stage and a {} in another", i, descriptorName(a.bindings[i]),
                                          descriptorName(b.bindings[i])));
        a.bindings[i] = b.bindings[i];
    }
    if (a.pushBytes && b.pushBytes && a.pushBytes != b.pushBytes)
        throw Error(name, fmt::format("the stages declare push-constant blocks of {} and {} bytes", a.pushBytes, b.pushBytes));
    a.pushBytes = std::max(a.pushBytes, b.pushBytes);
}

void checkPushBytes(const ShaderInterface& s, uint32_t cppBytes, const std::string& name) {
    if (s.pushBytes != cppBytes)
        throw Error(name, fmt::format("push constants: C++ fills {} bytes, the shader declares {}", cppBytes, s.pushBytes));
}

const char* descriptorName(VkDescriptorType t) {
    switch (t) {
        case VK_DESCRIPTOR_TYPE_SAMPLER:
            return "sampler";
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
            return "combined image sampler";
        case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
            return "sampled image";
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
            return "storage image";
        case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER:
            return "uniform texel buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER:
            return "storage texel buffer";
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
            return "uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
            return "storage buffer";
        default:
            return "unused binding";
    }
}

}  // namespace afterglow::gpu
