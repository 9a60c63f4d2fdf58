#include "gpu/pipeline.h"

#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <utility>

#include "asset/scene.h"
#include "core/error.h"

namespace afterglow::gpu {

// Releases what this pipeline holds, then takes o's handles. release(), not this->~Pipeline():
// calling the destructor ends the members' lifetimes, and assigning into the destroyed
// bindings vector afterwards freed its buffer twice (the hot-reload crash).
Pipeline& Pipeline::operator=(Pipeline&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
        layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
        setLayout_ = std::exchange(o.setLayout_, VK_NULL_HANDLE);
        bindPoint_ = o.bindPoint_;
        interface_ = std::move(o.interface_);
        name_ = std::move(o.name_);
    }
    return *this;
}

Pipeline::~Pipeline() { release(); }

void Pipeline::release() {
    if (!ctx_) return;
    VkDevice d = ctx_->device();
    if (pipeline_) {
        vkDestroyPipeline(d, pipeline_, nullptr);
        ctx_->countObjects(-1);
    }
    if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
    if (setLayout_) vkDestroyDescriptorSetLayout(d, setLayout_, nullptr);
    pipeline_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
    setLayout_ = VK_NULL_HANDLE;
}

void Pipeline::createLayout(VkShaderStageFlags stages) {
    std::vector<VkDescriptorSetLayoutBinding> b;
    for (size_t i = 0; i < interface_.bindings.size(); ++i)
        if (interface_.bindings[i] != kUnusedBinding) b.push_back({uint32_t(i), interface_.bindings[i], 1, stages, nullptr});
    VkDescriptorSetLayoutCreateInfo dci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dci.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    dci.bindingCount = uint32_t(b.size());
    dci.pBindings = b.data();
    check(vkCreateDescriptorSetLayout(ctx_->device(), &dci, nullptr, &setLayout_), "vkCreateDescriptorSetLayout");
    VkPushConstantRange pc{stages, 0, interface_.pushBytes};
    VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    lci.setLayoutCount = 1;
    lci.pSetLayouts = &setLayout_;
    lci.pushConstantRangeCount = interface_.pushBytes ? 1 : 0;
    lci.pPushConstantRanges = &pc;
    check(vkCreatePipelineLayout(ctx_->device(), &lci, nullptr, &layout_), "vkCreatePipelineLayout");
}

static VkShaderModule makeModule(Context& ctx, const std::vector<uint32_t>& spv) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = spv.size() * 4;
    ci.pCode = spv.data();
    VkShaderModule m;
    check(vkCreateShaderModule(ctx.device(), &ci, nullptr, &m), "vkCreateShaderModule");
    return m;
}

static std::string nameOf(const ShaderSource& s) { return s.file + ":" + s.entry; }

// The interface of a shader that is to be filled with `pushBytes` of push constants.
static ShaderInterface checkedInterface(const std::vector<uint32_t>& spv, const ShaderSource& src, uint32_t pushBytes) {
    ShaderInterface i = reflectShader(spv, nameOf(src));
    checkPushBytes(i, pushBytes, nameOf(src));
    if (i.pushBytes > kPushConstantBytes)
        throw Error(nameOf(src),
                    fmt::format("push constants of {} bytes, more than the {} every device has", i.pushBytes, kPushConstantBytes));
    return i;
}

Pipeline Pipeline::compute(Context& ctx, ShaderCompiler& sc, const ShaderSource& src, uint32_t pushBytes) {
    Pipeline p;
    p.ctx_ = &ctx;
    p.bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
    p.name_ = nameOf(src);
    std::vector<uint32_t> spv = sc.compile(src);
    p.interface_ = checkedInterface(spv, src, pushBytes);
    p.createLayout(VK_SHADER_STAGE_COMPUTE_BIT);
    VkShaderModule m = makeModule(ctx, spv);
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, m, src.entry.c_str(), nullptr};
    ci.layout = p.layout_;
    VkResult r = vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p.pipeline_);
    vkDestroyShaderModule(ctx.device(), m, nullptr);
    check(r, fmt::format("vkCreateComputePipelines({})", src.file).c_str());
    ctx.countObjects(1);
    return p;
}

namespace {

// The fixed-function state of a graphics pipeline, built from its description; it holds every
// struct the create info points to, so it lives (unmoved) until the pipeline is created.
struct FixedFunction {
    VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[4] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
        {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, tangent)},
        {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
    };
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    std::vector<VkPipelineColorBlendAttachmentState> blends;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    std::vector<VkDynamicState> dyn = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};

    explicit FixedFunction(const Pipeline::GraphicsDesc& d) : blends(d.colorFormats.size()) {
        if (d.meshVertices) {
            vi.vertexBindingDescriptionCount = 1;
            vi.pVertexBindingDescriptions = &vb;
            vi.vertexAttributeDescriptionCount = d.positionOnly ? 1 : 4;
            vi.pVertexAttributeDescriptions = va;
        }
        ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
        vp.viewportCount = 1;
        vp.scissorCount = 1;
        rs.polygonMode = VK_POLYGON_MODE_FILL;
        rs.cullMode = d.cull;
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        rs.depthBiasEnable = d.depthBias;
        ms.rasterizationSamples = d.samples;
        ds.depthTestEnable = d.depthFormat != VK_FORMAT_UNDEFINED;
        ds.depthWriteEnable = d.depthWrite;
        ds.depthCompareOp = d.depthCompare;
        for (auto& b : blends) b.colorWriteMask = 0xf;
        cb.attachmentCount = uint32_t(blends.size());
        cb.pAttachments = blends.data();
        if (d.depthBias) dyn.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
        if (d.dynamicFrontFace) dyn.push_back(VK_DYNAMIC_STATE_FRONT_FACE);  // core in Vulkan 1.3
        dy.dynamicStateCount = uint32_t(dyn.size());
        dy.pDynamicStates = dyn.data();
        ri.colorAttachmentCount = uint32_t(d.colorFormats.size());
        ri.pColorAttachmentFormats = d.colorFormats.data();
        ri.depthAttachmentFormat = d.depthFormat;
    }
    FixedFunction(const FixedFunction&) = delete;
    FixedFunction& operator=(const FixedFunction&) = delete;

    void fill(VkGraphicsPipelineCreateInfo& ci) const {
        ci.pNext = &ri;
        ci.pVertexInputState = &vi;
        ci.pInputAssemblyState = &ia;
        ci.pViewportState = &vp;
        ci.pRasterizationState = &rs;
        ci.pMultisampleState = &ms;
        ci.pDepthStencilState = &ds;
        ci.pColorBlendState = &cb;
        ci.pDynamicState = &dy;
    }
};

}  // namespace

Pipeline Pipeline::graphics(Context& ctx, ShaderCompiler& sc, const GraphicsDesc& d) {
    Pipeline p;
    p.ctx_ = &ctx;
    p.bindPoint_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
    p.name_ = nameOf(d.vertex);
    std::vector<VkShaderModule> modules;
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    auto addStage = [&](const ShaderSource& s, VkShaderStageFlagBits stage) {
        ShaderSource src = s;
        src.stage = stage;
        std::vector<uint32_t> spv = sc.compile(src);
        ShaderInterface i = reflectShader(spv, nameOf(src));
        if (stages.empty()) p.interface_ = i;
        else mergeInterface(p.interface_, i, nameOf(src));
        modules.push_back(makeModule(ctx, spv));
        stages.push_back(
            {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, stage, modules.back(), s.entry.c_str(), nullptr});
    };
    try {
        addStage(d.vertex, VK_SHADER_STAGE_VERTEX_BIT);
        if (!d.fragment.file.empty()) addStage(d.fragment, VK_SHADER_STAGE_FRAGMENT_BIT);
        checkPushBytes(p.interface_, d.pushBytes, p.name_);
        p.createLayout(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);
    } catch (...) {
        for (auto m : modules) vkDestroyShaderModule(ctx.device(), m, nullptr);
        throw;
    }

    FixedFunction fixed(d);
    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    fixed.fill(ci);
    ci.stageCount = uint32_t(stages.size());
    ci.pStages = stages.data();
    ci.layout = p.layout_;
    VkResult r = vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p.pipeline_);
    for (auto m : modules) vkDestroyShaderModule(ctx.device(), m, nullptr);
    check(r, fmt::format("vkCreateGraphicsPipelines({})", d.vertex.file).c_str());
    ctx.countObjects(1);
    return p;
}

Descriptors& Descriptors::sampled(uint32_t binding, VkImageView view, VkImageLayout layout) {
    Entry e{binding, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE};
    e.image = {VK_NULL_HANDLE, view, layout};
    entries_.push_back(e);
    return *this;
}
Descriptors& Descriptors::storage(uint32_t binding, VkImageView view) {
    Entry e{binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
    e.image = {VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
    entries_.push_back(e);
    return *this;
}
Descriptors& Descriptors::sampler(uint32_t binding, VkSampler s) {
    Entry e{binding, VK_DESCRIPTOR_TYPE_SAMPLER};
    e.image = {s, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED};
    entries_.push_back(e);
    return *this;
}
Descriptors& Descriptors::uniform(uint32_t binding, VkBuffer b, VkDeviceSize size) {
    Entry e{binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER};
    e.buf = {b, 0, size};
    entries_.push_back(e);
    return *this;
}
Descriptors& Descriptors::buffer(uint32_t binding, VkBuffer b, VkDeviceSize size) {
    Entry e{binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    e.buf = {b, 0, size};
    entries_.push_back(e);
    return *this;
}

void Descriptors::push(Context& ctx, VkCommandBuffer cmd, const Pipeline& p) {
    // Once per pass per frame: on the stack, no allocation. A set of more than 64 bindings is a
    // shader that needs this raised.
    constexpr size_t kMaxBindings = 64;
    if (p.bindings().size() > kMaxBindings || entries_.size() > kMaxBindings)
        throw Error(p.name(), fmt::format("more than {} descriptor bindings", kMaxBindings));
    std::array<VkWriteDescriptorSet, kMaxBindings> writes;
    uint32_t count = 0;
    uint64_t given = 0;  // bit i: binding i was given
    for (Entry& e : entries_) {
        VkDescriptorType want = e.binding < p.bindings().size() ? p.bindings()[e.binding] : kUnusedBinding;
        if (want == kUnusedBinding) continue;  // an entry point that does not read it (two share a file)
        if (want != e.type)
            throw Error(p.name(), fmt::format("binding {}: given a {}, the shader declares a {}", e.binding, descriptorName(e.type),
                                              descriptorName(want)));
        given |= uint64_t(1) << e.binding;
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = e.binding;
        w.descriptorCount = 1;
        w.descriptorType = e.type;
        if (e.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER || e.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) w.pBufferInfo = &e.buf;
        else w.pImageInfo = &e.image;
        writes[count++] = w;
    }
    for (size_t i = 0; i < p.bindings().size(); ++i)
        if (!(given >> i & 1) && p.bindings()[i] != kUnusedBinding)
            throw Error(p.name(), fmt::format("binding {} (a {}) was not given", i, descriptorName(p.bindings()[i])));
    ctx.cmdPushDescriptorSet(cmd, p.bindPoint(), p.layout(), 0, count, writes.data());
}

void bindPipeline(VkCommandBuffer cmd, const Pipeline& p) { vkCmdBindPipeline(cmd, p.bindPoint(), p.handle()); }

void pushConstants(VkCommandBuffer cmd, const Pipeline& p, const void* data, uint32_t bytes) {
    if (bytes != p.pushBytes())
        throw Error(p.name(), fmt::format("pushed {} bytes of push constants into a {}-byte block", bytes, p.pushBytes()));
    VkShaderStageFlags stages = p.bindPoint() == VK_PIPELINE_BIND_POINT_COMPUTE ? VK_SHADER_STAGE_COMPUTE_BIT
                                                                                : VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    vkCmdPushConstants(cmd, p.layout(), stages, 0, bytes, data);
}

void dispatch2D(VkCommandBuffer cmd, uint32_t w, uint32_t h) { vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1); }

}  // namespace afterglow::gpu

namespace afterglow::gpu {

static std::string keyOf(const ShaderSource& s) {
    std::string k = s.file + "|" + s.entry + "|" + std::to_string(int(s.stage));
    for (auto& [a, b] : s.defines) k += "|" + a + "=" + b;
    return k + "|" + s.prelude;
}

const Pipeline& PipelineCache::compute(const ShaderSource& src, uint32_t pushBytes) {
    std::string key = "compute:" + keyOf(src);
    for (auto& e : pipelines_)
        if (e.key == key) {
            checkPushBytes(ShaderInterface{{}, e.pipeline->pushBytes()}, pushBytes, e.pipeline->name());
            return *e.pipeline;
        }
    Entry e{key, std::make_unique<Pipeline>(Pipeline::compute(ctx_, sc_, src, pushBytes)), true, src, pushBytes, {}};
    pipelines_.push_back(std::move(e));
    return *pipelines_.back().pipeline;
}

const Pipeline& PipelineCache::graphics(const std::string& key, const Pipeline::GraphicsDesc& desc) {
    std::string k = "graphics:" + key;
    for (auto& e : pipelines_)
        if (e.key == k) return *e.pipeline;
    Entry e{k, std::make_unique<Pipeline>(Pipeline::graphics(ctx_, sc_, desc)), false, {}, {}, desc};
    pipelines_.push_back(std::move(e));
    return *pipelines_.back().pipeline;
}

void PipelineCache::reloadAll() {
    std::vector<Pipeline> fresh;
    fresh.reserve(pipelines_.size());
    for (const Entry& e : pipelines_)  // throws on the first broken shader; nothing replaced yet
        fresh.push_back(e.isCompute ? Pipeline::compute(ctx_, sc_, e.source, e.pushBytes) : Pipeline::graphics(ctx_, sc_, e.graphics));
    vkDeviceWaitIdle(ctx_.device());
    for (size_t i = 0; i < pipelines_.size(); ++i) *pipelines_[i].pipeline = std::move(fresh[i]);
}

ShaderWatcher::ShaderWatcher(std::filesystem::path root) : root_(std::move(root)) { latest_ = scan(); }

std::filesystem::file_time_type ShaderWatcher::scan() const {
    // min(), not {}: libstdc++'s file clock has its epoch in 2174, so real file times are negative.
    std::filesystem::file_time_type t = std::filesystem::file_time_type::min();
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(root_, ec); !ec && it != std::filesystem::recursive_directory_iterator();
         it.increment(ec)) {
        auto ext = it->path().extension();
        if (ext == ".hlsl" || ext == ".hlsli") t = std::max(t, it->last_write_time(ec));
    }
    return t;
}

bool ShaderWatcher::changed() {
    auto t = scan();
    if (t == latest_) return false;
    latest_ = t;
    return true;
}

}  // namespace afterglow::gpu
