#pragma once
// What every post-process unit sees: the graph, the device, pipelines and samplers, and the
// frame's named inputs. An effect adds its passes and returns its output resource.
#include <array>
#include <cstring>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <span>
#include <string>

#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace afterglow::post {

// What changes every frame, the same for every pass; read when passes are recorded (never part
// of the graph's shape). The temporal effects build on it.
struct FrameParams {
    uint32_t index = 0;                  // frames this renderer rendered before this one
    float dt = 1.0f / 60.0f;             // seconds since the previous frame (FrameRequest::frameTime)
    glm::vec2 jitter{0.0f};              // sub-pixel offset of the projection, in pixels (FrameRequest::jitter)
    glm::mat4 projUnjittered{1};         // this frame's projection without the jitter
    glm::mat4 prevView{1}, prevProj{1};  // the previous frame's view and unjittered projection
    bool hasPrevious = false;            // false on the first frame and when the output size changed
};

// The camera's lens and shutter in SI units (the scene's Lens, asset/scene.h): depth of field's
// circle of confusion, motion blur's exposure time and the camera exposure read it.
struct CameraLens {
    float apertureDiameter = 0.0f;  // metres (focal length / f-number)
    float focusDistance = 10.0f;    // metres along the view axis
    float focalLength = 0.029f;     // metres
    float shutter = 1.0f / 120.0f;  // seconds open
    float ev100 = 0.0f;             // the exposure value of aperture, shutter and ISO
};

struct FrameInputs {
    graph::ResourceId hdr = -1;         // linear HDR colour (RGBA16F)
    graph::ResourceId depth = -1;       // reversed-Z depth (R of a depth or R32F image)
    graph::ResourceId normal = -1;      // view-space normal, octahedral (RG)
    graph::ResourceId material = -1;    // roughness, metallic/Ks, reflectivity, model
    graph::ResourceId velocity = -1;    // motion since the previous frame, UV units (RG), sky included
    graph::ResourceId specular = -1;    // the environment specular's weight (rgb) and whether it was added (a)
    graph::ResourceId reflection = -1;  // render::FrameRequest::reflection: in place of SSR's trace
    graph::ResourceId backDepth = -1;   // the closest back face's reversed-Z depth (hdr's size, 1 sample; 0: none)
    // render.planar_reflection's reflection (render/planar_reflection.h; -1 without it), hdr's size:
    // rgb the radiance reflected by a surface on its plane, a its coverage, a = -1 off the plane.
    graph::ResourceId planarReflection = -1;
    uint32_t width = 0, height = 0;                      // what the effects work at: the render size, or
                                                         // the output size after an upscaling effect
    uint32_t outputWidth = 0, outputHeight = 0;          // the final image's size (render.resolution_scale)
    uint32_t samples = 1;                                // of depth/normal/material/velocity: >1 only for scene inputs under MSAA
    bool accumulates = false;                            // an enabled effect accumulates jittered frames (chainAccumulates)
    glm::mat4 view{1}, proj{1}, invProj{1}, invView{1};  // proj includes params.jitter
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
    CameraLens lens;
    FrameParams params;
};

// An image that outlives the frame: an effect's output of the previous frame (post/effect.h,
// readHistory). Between frames it rests in TRANSFER_DST_OPTIMAL, where keepHistory's copy
// leaves it.
struct History {
    std::unique_ptr<gpu::Image> image;
    bool valid = false;  // holds a previous frame's output (false when new or re-created)
};

// State that outlives a frame (auto exposure's adaptation, history, look-up tables): buffers and
// images by name, created on first use (buffers and history images zero-filled).
class PostState {
public:
    explicit PostState(gpu::Context& ctx) : ctx_(ctx) {}
    gpu::Buffer& buffer(const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage);
    gpu::Buffer* find(const std::string& name);  // nullptr if no effect made it
    // Re-created, cleared and marked invalid when its size or format differs from the last call.
    History& history(const std::string& name, uint32_t width, uint32_t height, VkFormat format);
    // A constant image (a look-up table): created from `d` and uploaded from `pixels` on the
    // first call with `name`, then returned as it is. It rests in READ_ONLY_OPTIMAL: import it
    // into a frame's graph with that layout and only read it.
    gpu::Image& image(const std::string& name, const gpu::ImageDesc& d, std::span<const uint8_t> pixels);
    gpu::Image* findImage(const std::string& name);  // nullptr if image() has not made it

private:
    gpu::Context& ctx_;
    std::vector<std::pair<std::string, std::unique_ptr<gpu::Buffer>>> buffers_;
    std::vector<std::pair<std::string, std::unique_ptr<History>>> histories_;
    std::vector<std::pair<std::string, std::unique_ptr<gpu::Image>>> images_;
};

struct PostContext {
    gpu::Context& ctx;
    PostState& state;
    gpu::PipelineCache& pipelines;
    gpu::Samplers& samplers;
    graph::RenderGraph& graph;
    const FrameInputs& frame;
    // The same frame at the output size (width, height = outputWidth, outputHeight), for the
    // effects after an upscaling one; kept as long as `frame` (recorded passes read both).
    const FrameInputs* atOutput = nullptr;
};

// Fills push constants when the pass is recorded (each frame, from that frame's values);
// returns the byte count (at most gpu::kPushConstantBytes).
using PushFn = std::function<uint32_t(uint8_t* dst)>;
// Push constants made by `make()` each time the pass is recorded, from that frame's values and
// the live settings: numeric settings then apply without rebuilding the graph.
template <class F>
PushFn pushWhenRecorded(F make) {
    return [make](uint8_t* dst) {
        auto value = make();
        static_assert(sizeof(value) <= gpu::kPushConstantBytes);
        std::memcpy(dst, &value, sizeof(value));
        return uint32_t(sizeof(value));
    };
}

// A full-screen compute pass: reads `inputs` (sampled, bindings 0..n-1), the linear-clamp
// sampler at n, writes one new image `output` (w×h, `format`, shown by debug views as `viewAs`)
// at n+1.
graph::ResourceId addFullscreenPass(PostContext& pc, const std::string& name, const gpu::Pipeline& pipe,
                                    const std::vector<graph::ResourceId>& inputs, const std::string& output, uint32_t w, uint32_t h,
                                    VkFormat format, PushFn push, graph::ViewAs viewAs = graph::ViewAs::Auto);

// History: "my output of the previous frame". readHistory imports it into this frame's graph as
// "<name>.history" (read it with Usage::Sampled); `*valid` says, when the passes are recorded,
// whether it holds a frame (false on the first frame and after a resize or a format change: then
// ignore it). keepHistory copies this frame's `current` into it at the end; every readHistory
// needs its keepHistory in the same frame.
struct HistoryHandle {
    graph::ResourceId previous = -1;
    History* history = nullptr;
    const bool* valid = nullptr;
};
HistoryHandle readHistory(PostContext& pc, const std::string& name, uint32_t width, uint32_t height, VkFormat format);
void keepHistory(PostContext& pc, const std::string& name, const HistoryHandle& h, graph::ResourceId current);

}  // namespace afterglow::post
