#pragma once
// Compute and graphics pipelines, each with one push-descriptor set (bindings pushed per dispatch
// or draw; lavapipe has no bindless) and a push-constant block. Both come from the shader: the
// set layout is reflected from its SPIR-V (gpu/reflection.h), and the size of the C++ struct that
// fills the push constants is checked against the shader's block when the pipeline is created.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "gpu/reflection.h"
#include "gpu/shader.h"

namespace afterglow::gpu {

constexpr uint32_t kPushConstantBytes = 128;  // the minimum every device guarantees

class Pipeline {
public:
    Pipeline() = default;
    ~Pipeline();
    Pipeline(Pipeline&& o) noexcept { *this = std::move(o); }
    Pipeline& operator=(Pipeline&& o) noexcept;

    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    VkPipelineBindPoint bindPoint() const { return bindPoint_; }
    const std::vector<VkDescriptorType>& bindings() const { return interface_.bindings; }
    uint32_t pushBytes() const { return interface_.pushBytes; }
    const std::string& name() const { return name_; }  // "post/bloom.hlsl:blur", for messages

    // `pushBytes`: sizeof the struct C++ pushes (0 = none); it must be the shader's block size.
    static Pipeline compute(Context& ctx, ShaderCompiler& sc, const ShaderSource& src, uint32_t pushBytes);

    struct GraphicsDesc {
        ShaderSource vertex, fragment;  // fragment.file empty = depth only
        std::vector<VkFormat> colorFormats;
        VkFormat depthFormat = VK_FORMAT_UNDEFINED;
        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
        VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
        VkCompareOp depthCompare = VK_COMPARE_OP_GREATER;  // reversed Z
        bool depthWrite = true;
        bool depthBias = false;
        bool meshVertices = true;       // the scene's Vertex layout; false = no vertex input
        bool positionOnly = false;      // only the position attribute (depth-only passes)
        bool dynamicFrontFace = false;  // vkCmdSetFrontFace per draw (mirrored instances flip it)
        uint32_t pushBytes = 0;         // sizeof the struct C++ pushes, checked against the shaders
    };
    static Pipeline graphics(Context& ctx, ShaderCompiler& sc, const GraphicsDesc& desc);

private:
    void release();
    void createLayout(VkShaderStageFlags stages);
    Context* ctx_ = nullptr;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
    VkPipelineBindPoint bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
    ShaderInterface interface_;
    std::string name_;
};

// Collects descriptors for binding 0..n of a pipeline and pushes them; each must be what the
// shader declares at that binding, and every binding it declares must be given (one it does not
// declare is left out: entry points of one file share bindings but need not read all of them).
class Descriptors {
public:
    Descriptors& sampled(uint32_t binding, VkImageView view, VkImageLayout layout = VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    Descriptors& storage(uint32_t binding, VkImageView view);
    Descriptors& sampler(uint32_t binding, VkSampler s);
    Descriptors& uniform(uint32_t binding, VkBuffer b, VkDeviceSize size = VK_WHOLE_SIZE);
    Descriptors& buffer(uint32_t binding, VkBuffer b, VkDeviceSize size = VK_WHOLE_SIZE);
    void push(Context& ctx, VkCommandBuffer cmd, const Pipeline& p);

private:
    struct Entry {
        uint32_t binding;
        VkDescriptorType type;
        VkDescriptorImageInfo image{};
        VkDescriptorBufferInfo buf{};
    };
    std::vector<Entry> entries_;
};

// Binds the pipeline and sets push constants (the pipeline's size, at most kPushConstantBytes).
void bindPipeline(VkCommandBuffer cmd, const Pipeline& p);
void pushConstants(VkCommandBuffer cmd, const Pipeline& p, const void* data, uint32_t bytes);
template <class Push>
void pushConstants(VkCommandBuffer cmd, const Pipeline& p, const Push& push) {
    pushConstants(cmd, p, &push, uint32_t(sizeof(Push)));
}
// Dispatches enough 8×8 groups to cover w×h.
void dispatch2D(VkCommandBuffer cmd, uint32_t w, uint32_t h);

}  // namespace afterglow::gpu

namespace afterglow::gpu {

// Pipelines by key, built on first use; effects fetch theirs from here each frame.
class PipelineCache {
public:
    PipelineCache(Context& ctx, ShaderCompiler& sc) : ctx_(ctx), sc_(sc) {}
    // `pushBytes` as for Pipeline::compute.
    const Pipeline& compute(const ShaderSource& src, uint32_t pushBytes = 0);
    const Pipeline& graphics(const std::string& key, const Pipeline::GraphicsDesc& desc);
    void clear() { pipelines_.clear(); }
    // Hot reload: rebuilds every pipeline from its current source. All or nothing: if any shader
    // fails to compile, the running pipelines stay and the compiler's message is thrown.
    // Pipelines are replaced in place, so references held by recorded passes stay valid.
    void reloadAll();
    size_t size() const { return pipelines_.size(); }
    Context& context() { return ctx_; }
    ShaderCompiler& compiler() { return sc_; }

private:
    Context& ctx_;
    ShaderCompiler& sc_;
    struct Entry {
        std::string key;
        std::unique_ptr<Pipeline> pipeline;
        bool isCompute;
        ShaderSource source;  // compute
        uint32_t pushBytes;
        Pipeline::GraphicsDesc graphics;  // graphics
    };
    std::vector<Entry> pipelines_;
};

// Watches the shader sources (.hlsl/.hlsli under a root) by modification time.
class ShaderWatcher {
public:
    explicit ShaderWatcher(std::filesystem::path root);
    bool changed();  // since the last call

private:
    std::filesystem::path root_;
    std::filesystem::file_time_type latest_{};
    std::filesystem::file_time_type scan() const;
};

}  // namespace afterglow::gpu
