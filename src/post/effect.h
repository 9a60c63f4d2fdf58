#pragma once
// What every post-process unit sees: the graph, the device, pipelines and samplers, and the
// frame's named inputs. An effect adds its passes and returns its output resource.
#include <array>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <glm/glm.hpp>

#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace afterglow::post {

struct FrameInputs {
    graph::ResourceId hdr = -1;       // linear HDR colour (RGBA16F)
    graph::ResourceId depth = -1;     // reversed-Z depth (R of a depth or R32F image)
    graph::ResourceId normal = -1;    // view-space normal, octahedral (RG)
    graph::ResourceId material = -1;  // roughness, metallic/Ks, reflectivity, model
    uint32_t width = 0, height = 0;
    glm::mat4 view{1}, proj{1}, invProj{1}, invView{1};
    // The environment, for reflections that leave the screen.
    VkImageView envMap = VK_NULL_HANDLE;
    float envIntensity = 1.0f, envRotation = 0.0f, envMips = 1.0f;
    bool envHasMap = false;
    glm::vec3 envColor{0.0f};
    // The brightest light (point/spot, or a directional light's direction) for the lens flare:
    // where it projects (uv), its reversed-Z depth (0 for directional), whether it is in front.
    glm::vec2 lightUv{0.0f};
    float lightDepth = 0.0f;
    bool lightInFront = false;
    glm::vec3 lightColor{0.0f};
    uint32_t frameIndex = 0;
};

// State that outlives a frame (auto exposure's adaptation, history): buffers by name, created on
// first use and zero-filled.
class PostState {
public:
    explicit PostState(gpu::Context& ctx) : ctx_(ctx) {}
    gpu::Buffer& buffer(const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage);
    gpu::Buffer* find(const std::string& name);  // nullptr if no effect made it

private:
    gpu::Context& ctx_;
    std::vector<std::pair<std::string, std::unique_ptr<gpu::Buffer>>> buffers_;
};

struct PostContext {
    gpu::Context& ctx;
    PostState& state;
    gpu::PipelineCache& pipelines;
    gpu::Samplers& samplers;
    graph::RenderGraph& graph;
    const FrameInputs& frame;
};

// Fills push constants when the pass is recorded (each frame, from that frame's values);
// returns the byte count (at most gpu::kPushConstantBytes).
using PushFn = std::function<uint32_t(uint8_t* dst)>;
template <class T>
PushFn pushOf(const T& value) {
    static_assert(sizeof(T) <= gpu::kPushConstantBytes);
    return [value](uint8_t* dst) {
        std::memcpy(dst, &value, sizeof(T));
        return uint32_t(sizeof(T));
    };
}

// A full-screen compute pass: reads `inputs` (sampled, bindings 0..n-1), the linear-clamp
// sampler at n, writes one new image `output` (w×h, `format`) at n+1.
graph::ResourceId addFullscreenPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe,
                                    const std::vector<graph::ResourceId>& inputs, const std::string& output, uint32_t w,
                                    uint32_t h, VkFormat format, PushFn push);

// Bindings of such a pass: n sampled images, a sampler, one storage image.
std::vector<VkDescriptorType> fullscreenBindings(size_t inputs);

}  // namespace afterglow::post
