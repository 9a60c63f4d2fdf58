#pragma once
// The frame: the scene uploaded once, then per frame a render graph of
//   shadow map (raster, depth only) → G-buffer (raster; MSAA or SSAA per settings)
//   → lighting (compute) → [SSAA resolve] → post chain → [debug view] → readback.
// The scene passes are functions of render/scene_passes.h; buildGraph is the list of calls. The
// graph is built again only when its shape changes (chainShapeKey); everything numeric and
// per-frame is read when the passes are recorded.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asset/scene.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"
#include "post/chain.h"

namespace afterglow::render {

struct SceneGpu;  // render/scene_gpu.h

struct FrameRequest {
    uint32_t width = 1280, height = 720;
    bool readLdr = true;           // display image (PNG)
    bool readHdr = false;          // linear HDR after the post chain's HDR part (EXR)
    std::optional<Camera> camera;  // else the scene's
    // Per-pass timing: GPU timestamps, or (serial) each pass submitted alone and timed on the
    // host, for CPU devices whose timestamps don't bracket compute work.
    bool serialTiming = false;
    // Also read back this graph resource (RGBA16F, RG16F or R16F, output size), e.g. "ssr.reflection"
    // or "lighting.velocity".
    std::string readResource;
    // Show this graph resource instead of the final image (mapped for display by its kind).
    std::string debugView;
    // Exposure (EV) for HDR debug views, before their display mapping (a slider in the viewer).
    float debugExposure = 0.0f;
    // Seconds since the previous frame: auto exposure adapts by it (the viewer passes real time;
    // render, bench and study a nominal 1/60 s).
    float frameTime = 1.0f / 60.0f;
    // Sub-pixel offset of the projection in pixels of the scene's size (the output's, or its
    // render.resolution_scale fraction), +x right, +y down: the image moves by it. An enabled
    // effect's jitter (TAA's Halton sequence) is added.
    glm::vec2 jitter{0.0f};
    // In place of the scene inputs' ambient visibility (post::addSceneInputs; ao.visibility): an
    // RGBA32F image at the lit image's size (the scene size, times the SSAA factor), R for the
    // diffuse ambient and IBL, G for the IBL specular's occlusion. The study lights with the
    // ray-traced AO through it.
    const Image* ambientOcclusion = nullptr;
    // In place of SSR's trace (ssr.reflection): an RGBA32F image at the scene size, the reflected
    // radiance (rgb) and its confidence (a) per pixel, composited as the trace's would be. The
    // study composites the ray-traced reflection through it: SSR's own ground truth frame.
    const Image* reflection = nullptr;
};

// The pass that copies the requested images to the host; FrameResult times it apart from the frame.
inline constexpr const char* kReadbackPass = "readback";

struct FrameResult {
    Image ldr, hdr;
    Image resource;                          // FrameRequest::readResource, as RGBA floats (empty if it did not run)
    std::vector<graph::PassTiming> timings;  // ms per pass (GPU timestamps, or serial wall time)
    bool serialTiming = false;
    double gpuMs = 0.0;       // the passes' times summed, the readback's apart
    double readbackMs = 0.0;  // the copy of the requested images to the host (kReadbackPass)
    // The host's side of render(), wall-clock ms: settings, uploads and any graph build before the
    // submit; recording the command buffer; from the submit to the GPU's completion (less the
    // recording); copying the read-back images into this result.
    struct HostTimes {
        double prepareMs = 0, recordMs = 0, waitMs = 0, copyMs = 0;
    } host;
    uint64_t transientBytes = 0, transientBytesWithoutAliasing = 0, persistentBytes = 0;
};

class Renderer {
public:
    Renderer(gpu::Context& ctx, gpu::ShaderCompiler& sc, const Scene& scene);
    ~Renderer();
    // Validates and applies the scene's render and post settings; throws Error on bad settings.
    FrameResult render(const FrameRequest& req);
    // The same into `out`, whose image storage is reused when the sizes allow: a loop of frames
    // (bench, a sequence) then allocates and page-faults no new multi-megabyte buffer each frame.
    void render(const FrameRequest& req, FrameResult& out);

    const Scene& scene() const { return scene_; }
    // The last frame's display image (RGBA8, in TRANSFER_SRC_OPTIMAL when it was read back).
    gpu::Image* displayImage() { return graph_ && ldrOut_ >= 0 ? &graph_->image(ldrOut_) : nullptr; }
    gpu::PipelineCache& pipelines() { return pipelines_; }
    const post::ChainSettings& postSettings() const { return post_; }
    post::ChainSettings& postSettings() { return post_; }  // changes apply from the next frame
    // The last frame's render graph, as text and as Graphviz dot (made on request, not per frame).
    std::string graphText() const;
    std::string graphDot() const;
    // Auto exposure's last luminance histogram (256 bins of log2 luminance over
    // [tonemap.min_ev, tonemap.max_ev]); empty when auto exposure has not run.
    std::vector<uint32_t> luminanceHistogram();
    // How many times the render graph was built: its shape (effects on or off, variants, sizes)
    // changed; numbers moving never build it.
    uint32_t graphBuilds() const { return graphBuilds_; }
    // The geometry path the last frame took (render.geometry, `auto` resolved).
    Geometry geometry() const { return geometry_; }
    // The last frame's inputs to the post chain, its per-frame parameters among them.
    const post::FrameInputs& frameInputs() const { return frameInputs_; }
    // Single-sample images of the last frame's graph that debugView can show.
    std::vector<std::string> viewableResources() const;

private:
    void buildGraph(const FrameRequest& req);
    graph::ResourceId addAmbientVisibility(const FrameRequest& req, const post::FrameInputs& surface);
    void uploadAmbientOcclusion(const Image& visibility, glm::uvec2 litSize);
    void uploadReflection(const Image& reflection, glm::uvec2 size);
    graph::ResourceId addDebugView(const std::string& name, uint32_t width, uint32_t height);
    void addReadback(const FrameRequest& req, const post::ChainOutputs& out);
    void updateFrameData(const FrameRequest& req);
    void prepareFrame(const FrameRequest& req);
    std::string graphKey(const FrameRequest& req, glm::uvec2 size) const;
    void copyOutputs(const FrameRequest& req, FrameResult& r) const;

    // render.geometry's path for these settings: auto measured once per MSAA state (render/geometry_choice.h).
    Geometry resolveGeometry(const RenderSettings& rs);

    gpu::Context& ctx_;
    gpu::ShaderCompiler& sc_;
    const Scene& scene_;
    gpu::PipelineCache pipelines_;
    gpu::Samplers samplers_;
    std::unique_ptr<SceneGpu> gpu_;
    post::ChainSettings post_;
    std::unique_ptr<graph::RenderGraph> graph_;
    std::string graphKey_;
    graph::ResourceId ldrOut_ = -1, hdrOut_ = -1;
    std::unique_ptr<gpu::Buffer> ldrReadback_, hdrReadback_, resourceReadback_;
    graph::ResourceId resourceOut_ = -1;
    size_t resourceChannels_ = 4;  // RGBA16F, RG16F or R16F
    post::FrameInputs frameInputs_;
    post::FrameInputs frameInputsAtOutput_;           // the same at the output size (after TAA upscales)
    post::FrameInputs frameInputsScene_;              // the same on the G-buffer, for the scene inputs (AO)
    post::FrameInputs frameInputsPlanar_;             // the mirrored image's size, for its pyramid (render/planar_reflection.h)
    std::unique_ptr<gpu::Image> aoOverride_;          // FrameRequest::ambientOcclusion, uploaded
    std::unique_ptr<gpu::Image> reflectionOverride_;  // FrameRequest::reflection, uploaded
    std::unique_ptr<post::PostState> postState_;
    uint32_t frameIndex_ = 0;
    // The previous frame's world -> clip (unjittered) and instance transforms: motion vectors.
    glm::mat4 prevViewProj_{1.0f};
    std::vector<glm::mat4> prevModels_;
    uint32_t graphBuilds_ = 0;
    Geometry geometry_ = Geometry::gbuffer;
    std::optional<Geometry> automatic_[2];  // auto's measured choice without and with MSAA
    float debugExposure_ = 0.0f;            // this frame's FrameRequest::debugExposure, read when passes run
};

}  // namespace afterglow::render
