#include "render/renderer.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "common/scene_data.hlsli"
#include "core/error.h"
#include "core/log.h"
#include "core/math.h"
#include "post/tonemap.h"
#include "render/debug_view_push.hlsli"
#include "render/geometry_choice.h"
#include "render/ibl.h"
#include "render/planar_reflection.h"
#include "render/scene_gpu.h"
#include "render/scene_passes.h"
#include "render/specular_ibl.h"
#include "render/visibility.h"

namespace afterglow::render {

using graph::PassKind;
using graph::ResourceId;
using graph::Usage;

namespace {

// The structs are written once, in shaders/common/scene_data.hlsli.
using shader::FrameConstants;
using shader::InstanceData;
using shader::LightData;
static_assert(sizeof(FrameConstants) == 800 && sizeof(InstanceData) == 320 && sizeof(LightData) == 64);

}  // namespace

// The image --debug-view names. lighting.depth/normal/material (the single-sample copies MSAA
// resolves for lighting) and gbuffer.depth/normal/material are the same images without MSAA, so
// either name shows them whatever the scene's anti-aliasing.
static graph::ResourceId debugViewSource(const graph::RenderGraph& gr, const std::string& name) {
    graph::ResourceId id = gr.find(name);
    if (id >= 0 && gr.resource(id).samples == VK_SAMPLE_COUNT_1_BIT) return id;
    for (auto [from, to] : {std::pair{"lighting.", "gbuffer."}, std::pair{"gbuffer.", "lighting."}})
        if (name.rfind(from, 0) == 0) {
            graph::ResourceId alias = gr.find(to + name.substr(std::strlen(from)));
            if (alias >= 0 && gr.resource(alias).samples == VK_SAMPLE_COUNT_1_BIT) return alias;
        }
    return id;
}

Renderer::Renderer(gpu::Context& ctx, gpu::ShaderCompiler& sc, const Scene& scene)
    : ctx_(ctx),
      sc_(sc),
      scene_(scene),
      pipelines_(ctx, sc),
      samplers_(ctx, materialAnisotropy(ctx, scene)),
      gpu_(std::make_unique<SceneGpu>()) {
    post_ = post::readChainSettings(scene.post, scene.file.empty() ? "(built-in scene)" : scene.file.string());
    postState_ = std::make_unique<post::PostState>(ctx);
    uploadScene(ctx, scene, *gpu_);
    prepareSpecularIbl(ctx, sc, scene, *gpu_);
}

Renderer::~Renderer() { vkDeviceWaitIdle(ctx_.device()); }

glm::mat4 shadowViewProj(const SceneGpu& g, const Light& l) {
    glm::vec3 c = (g.boundsMin + g.boundsMax) * 0.5f;
    float r = std::max(0.5f * glm::length(g.boundsMax - g.boundsMin), 1e-3f);
    glm::vec3 eye = c - l.direction * (2.0f * r);
    glm::mat4 view = viewMatrix(eye, c);
    return orthoReversedZ(-r, r, -r, r, 0.5f * r, 3.5f * r) * view;
}

namespace {

// The size the scene renders at before any supersampling: the output's, or its
// render.resolution_scale fraction (TAA reconstructs the output size).
glm::uvec2 sceneSize(const FrameRequest& req, const RenderSettings& rs) {
    if (rs.resolutionScale >= 1.0f) return {req.width, req.height};
    auto scaled = [&](uint32_t n) { return std::max(1u, uint32_t(std::lround(float(n) * rs.resolutionScale))); };
    return {scaled(req.width), scaled(req.height)};
}

// The frame's uniform block: camera (its projection moved by the request's sub-pixel jitter),
// environment, shadow and anti-aliasing parameters.
FrameConstants frameConstants(const SceneGpu& g, const Scene& scene, const Camera& cam, const FrameRequest& req,
                              const glm::mat4& unjittered) {
    const RenderSettings& rs = scene.render;
    uint32_t k = rs.aa == AntiAliasing::ssaa ? uint32_t(rs.ssaaFactor) : 1u;
    const glm::uvec2 size = sceneSize(req, rs);
    uint32_t rw = size.x * k, rh = size.y * k;
    FrameConstants f{};
    f.view = viewMatrix(cam.position, cam.target);
    // The jitter moves clip space by whole NDC units per 2 pixels; on top of the projection.
    glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(2.0f * req.jitter / glm::vec2(size), 0.0f));
    f.proj = shift * unjittered;
    f.viewProj = f.proj * f.view;
    f.invView = glm::inverse(f.view);
    f.invProj = glm::inverse(f.proj);
    f.viewport = {float(rw), float(rh), 1.0f / float(rw), 1.0f / float(rh)};
    f.cameraPosWorld = glm::vec4(cam.position, 1);
    f.ambient = glm::vec4(glm::vec3(rs.ambient), 0.0f);
    const Environment& env = scene.environment;
    uint32_t envFlags = (env.background ? shader::ENV_BACKGROUND : 0) | (env.ibl ? shader::ENV_IBL : 0) |
                        (!env.image.empty() ? shader::ENV_HAS_MAP : 0) | (g.dfg.desc().width > 1 ? shader::ENV_DFG_LUT : 0);
    f.envParams = {env.intensity, glm::radians(env.rotation), float(g.envMips), float(envFlags)};
    f.envColor = glm::vec4(env.color, 0);
    f.shadowParams = {rs.shadowBias, float(rs.shadowPcf), 1.0f / float(rs.shadowMapSize), g.hasShadow ? float(g.shadowLight) : -1.0f};
    if (g.hasShadow) f.shadowFromView = shadowViewProj(g, scene.lights[size_t(g.shadowLight)]) * f.invView;
    f.counts = {uint32_t(scene.lights.size()), rs.aa == AntiAliasing::msaa ? uint32_t(rs.msaaSamples) : 1u, k, 0};
    for (int i = 0; i < 9; ++i) f.sh[i] = glm::vec4(g.sh[size_t(i)], 0);
    return f;
}

// `prevModels`: each instance's transform in the previous frame (for its motion), or empty when
// there is none to compare with (then it did not move).
void uploadInstances(ViewBuffers& g, const Scene& scene, const FrameConstants& f, const std::vector<glm::mat4>& prevModels) {
    std::vector<InstanceData> inst;
    const bool hasPrev = prevModels.size() == scene.instances.size();
    for (size_t k = 0; k < scene.instances.size(); ++k) {
        const glm::mat4& model = scene.instances[k].transform;
        glm::mat4 mv = f.view * model;
        glm::mat4 nv = glm::mat4(normalMatrix(mv));
        // A mirror (the instance's, or the planar reflection's view) reverses the bitangent's
        // handedness too: the shader multiplies tangent.w by this.
        nv[3][3] = glm::determinant(glm::mat3(mv)) < 0.0f ? -1.0f : 1.0f;
        glm::mat4 prevModel = hasPrev ? prevModels[k] : model;
        inst.push_back({mv, nv, f.proj * mv, f.viewProjUnjittered * model, f.prevViewProjUnjittered * prevModel});
    }
    if (!inst.empty()) g.instances.write(inst.data(), inst.size() * sizeof(InstanceData));
}

void uploadLights(ViewBuffers& g, const Scene& scene, const FrameConstants& f) {
    std::vector<LightData> lights;
    for (const Light& l : scene.lights) {
        float type = l.type == Light::Type::Directional ? 0.0f : l.type == Light::Type::Point ? 1.0f : 2.0f;
        glm::vec3 p = glm::vec3(f.view * glm::vec4(l.position, 1));
        glm::vec3 d = glm::normalize(glm::vec3(f.view * glm::vec4(l.direction, 0)));
        lights.push_back({glm::vec4(p, type),
                          glm::vec4(d, l.range),
                          glm::vec4(l.color * l.intensity, l.inverseSquare ? 1.0f : 0.0f),
                          {std::cos(glm::radians(l.outerAngle)), std::cos(glm::radians(l.innerAngle)), 0, 0}});
    }
    if (!lights.empty()) g.lights.write(lights.data(), lights.size() * sizeof(LightData));
}

// What the post chain reads of this frame (post::FrameInputs), the previous frame's camera kept.
// `hasPrevious`: the last frame was this one's predecessor at the same size.
void updateFrameInputs(post::FrameInputs& fi, uint32_t& frameIndex, const SceneGpu& g, const Environment& env, const FrameRequest& req,
                       glm::uvec2 size, const FrameConstants& f, const glm::mat4& unjittered, bool hasPrevious) {
    // The previous frame's camera, before this frame's replaces it.
    post::FrameParams& fp = fi.params;
    fp.hasPrevious = hasPrevious;
    fp.prevView = frameIndex > 0 ? fi.view : f.view;
    fp.prevProj = frameIndex > 0 ? fp.projUnjittered : unjittered;
    fp.projUnjittered = unjittered;
    fp.index = frameIndex++;
    fp.dt = req.frameTime;
    fp.jitter = req.jitter;
    fi.width = size.x;
    fi.height = size.y;
    fi.outputWidth = req.width;
    fi.outputHeight = req.height;
    fi.view = f.view;
    fi.proj = f.proj;
    fi.invProj = f.invProj;
    fi.invView = f.invView;
    fi.envMap = g.specularView();
    fi.envIntensity = env.intensity;
    fi.envRotation = glm::radians(env.rotation);
    fi.envMips = float(g.envMips);
    fi.envHasMap = !env.image.empty();
    fi.envColor = env.color;
}

// The frame as the effects after an upscaling one see it: the same inputs at the output size.
post::FrameInputs atOutputSize(const post::FrameInputs& fi, const FrameRequest& req) {
    post::FrameInputs out = fi;
    out.width = req.width;
    out.height = req.height;
    return out;
}

// The frame as the scene inputs (AO) see it, before lighting: this frame's values on the
// G-buffer's images, size and sample count (those of `surface`).
post::FrameInputs beforeLighting(const post::FrameInputs& fi, const post::FrameInputs& surface) {
    post::FrameInputs out = fi;
    out.hdr = -1;
    out.depth = surface.depth;
    out.normal = surface.normal;
    out.material = surface.material;
    out.velocity = surface.velocity;
    out.width = surface.width;
    out.height = surface.height;
    out.samples = surface.samples;
    return out;
}

// Where the lens flare's light is on screen: the brightest point or spot light, else the first
// directional one.
void placeFlare(post::FrameInputs& fi, const Scene& scene, const FrameConstants& f, const Camera& cam) {
    const Light* flare = nullptr;
    for (const Light& l : scene.lights)
        if (l.type != Light::Type::Directional && (!flare || l.intensity > flare->intensity)) flare = &l;
    if (!flare)
        for (const Light& l : scene.lights)
            if (l.type == Light::Type::Directional) {
                flare = &l;
                break;
            }
    fi.lightInFront = false;
    fi.lightColor = glm::vec3(0);
    if (flare) {
        bool directional = flare->type == Light::Type::Directional;
        glm::vec4 pv = directional ? f.view * glm::vec4(-flare->direction, 0.0f) : f.view * glm::vec4(flare->position, 1.0f);
        if (directional) pv = glm::vec4(glm::vec3(pv) * cam.zFar * 0.5f, 1.0f);
        glm::vec4 clip = f.proj * pv;
        fi.lightInFront = pv.z < -cam.zNear && clip.w > 0.0f;
        if (fi.lightInFront) {
            glm::vec3 ndc = glm::vec3(clip) / clip.w;
            fi.lightUv = glm::vec2(ndc.x, ndc.y) * 0.5f + 0.5f;
            fi.lightDepth = directional ? 0.0f : ndc.z;
        }
        fi.lightColor = flare->color * flare->intensity;
    }
}

}  // namespace

void Renderer::updateFrameData(const FrameRequest& req) {
    SceneGpu& g = *gpu_;
    const Camera& cam = req.camera ? *req.camera : scene_.camera;
    glm::mat4 unjittered = perspectiveReversedZ(glm::radians(cam.fov), float(req.width) / float(req.height), cam.zNear, cam.zFar);
    FrameConstants f = frameConstants(g, scene_, cam, req, unjittered);
    // Motion is measured against the previous frame when it is this frame's predecessor at the
    // same size; otherwise nothing moved.
    const glm::uvec2 size = sceneSize(req, scene_.render);
    // (A new render size alone keeps it: motion is in UV units and TAA's history at the output
    // size, so dynamic resolution moves the scale without a reset.)
    const bool hasPrevious = frameIndex_ > 0 && frameInputs_.outputWidth == req.width && frameInputs_.outputHeight == req.height;
    f.viewProjUnjittered = unjittered * f.view;
    f.prevViewProjUnjittered = hasPrevious ? prevViewProj_ : f.viewProjUnjittered;
    f.clipPlane = {0.0f, 0.0f, 0.0f, 1.0f};
    // The frame's index while an effect accumulates frames (TAA), else 0: the planar reflection's
    // rays turn with it, so that the frames average different rays.
    f.ambient.w = post::chainAccumulates(post_) ? float(frameIndex_ % 4096u) : 0.0f;
    if (scene_.render.planarReflection) {
        f.reflectionPlane = glm::transpose(f.invView) * reflectionPlane(scene_.render);
        FrameConstants m = mirrorFrameConstants(f, scene_.render, mirrorSize(size, scene_.render));
        g.mirror.frameUbo.write(&m, sizeof(m));
        uploadInstances(g.mirror, scene_, m, {});
        uploadLights(g.mirror, scene_, m);
    }
    g.camera.frameUbo.write(&f, sizeof(f));
    uploadInstances(g.camera, scene_, f, hasPrevious ? prevModels_ : std::vector<glm::mat4>{});
    uploadLights(g.camera, scene_, f);
    prevViewProj_ = f.viewProjUnjittered;
    prevModels_.clear();
    for (const Instance& i : scene_.instances) prevModels_.push_back(i.transform);
    updateFrameInputs(frameInputs_, frameIndex_, g, scene_.environment, req, size, f, unjittered, hasPrevious);
    frameInputs_.lens = {cam.lens.apertureDiameter(), cam.lens.focusDistance, cam.lens.focalLength * 1e-3f, cam.lens.shutter,
                         cam.lens.ev100()};
    placeFlare(frameInputs_, scene_, f, cam);
}

// The first alpha-masked material an instance draws with, or -1.
static int firstMaskedMaterial(const Scene& scene) {
    for (const Instance& in : scene.instances) {
        int m = scene.meshes[size_t(in.mesh)].material;
        if (scene.materials[size_t(m)].alphaMask) return m;
    }
    return -1;
}

Geometry Renderer::resolveGeometry(const RenderSettings& rs) {
    // The compute rasterizer has no alpha test (it binds no material textures): cut-outs would be
    // drawn solid. An explicit choice is refused; auto takes the reference instead.
    const int masked = firstMaskedMaterial(scene_);
    if (rs.geometry == Geometry::compute && masked >= 0)
        throw Error(
            "render.geometry",
            fmt::format("compute has no alpha test, and material {}{} is alpha-masked: use visibility or gbuffer", masked,
                        scene_.materials[size_t(masked)].name.empty() ? std::string()
                                                                      : fmt::format(" ('{}')", scene_.materials[size_t(masked)].name)));
    Geometry automatic = Geometry::gbuffer;
    if (rs.geometry == Geometry::automatic) {
        std::optional<Geometry>& known = automatic_[rs.msaa() ? 1 : 0];
        if (!known) known = automaticGeometry(ctx_, sc_, rs.msaa());
        automatic = *known == Geometry::compute && masked >= 0 ? Geometry::gbuffer : *known;
    }
    return geometryPath(ctx_, rs, automatic);
}

void Renderer::buildGraph(const FrameRequest& req) {
    const glm::uvec2 size = sceneSize(req, scene_.render);
    FrameShape shape = frameShape(ctx_, scene_.render, size.x, size.y);
    graph_ = std::make_unique<graph::RenderGraph>(ctx_);
    ScenePassContext sp{ctx_, pipelines_, samplers_, *graph_, *gpu_, scene_};
    geometry_ = resolveGeometry(scene_.render);
    const Geometry geometry = geometry_;
    ResourceId shadow = addShadowPass(sp, uint32_t(scene_.render.shadowMapSize), geometry);
    GBuffer gbuffer = addSurfacePasses(sp, shape, geometry);
    post::FrameInputs surface;
    surface.depth = gbuffer.depth;
    surface.normal = gbuffer.normal;
    surface.material = gbuffer.material;
    surface.velocity = gbuffer.velocity;
    surface.width = shape.renderWidth;
    surface.height = shape.renderHeight;
    surface.samples = uint32_t(shape.samples);
    frameInputs_.accumulates = post::chainAccumulates(post_);
    ResourceId ambient = addAmbientVisibility(req, surface);
    LitFrame lit = addLightingPass(sp, shape, gbuffer, shadow, ambient);
    if (shape.ssaa()) lit = addSsaaResolvePass(sp, shape, gbuffer, lit);
    frameInputs_.hdr = lit.hdr;
    frameInputs_.depth = lit.depth;
    frameInputs_.normal = lit.normal;
    frameInputs_.material = lit.material;
    frameInputs_.velocity = lit.velocity;
    frameInputs_.specular = lit.specular;
    frameInputs_.backDepth = addBackDepthPass(sp, shape, geometry);
    frameInputs_.planarReflection =
        scene_.render.planarReflection ? addPlanarReflection(sp, *postState_, frameInputsPlanar_, lit, shadow, size, geometry) : -1;
    frameInputs_.reflection = req.reflection ? graph_->import("ssr.given", *reflectionOverride_, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL) : -1;
    frameInputsAtOutput_ = atOutputSize(frameInputs_, req);  // the ids just set, for the effects' building
    post::PostContext pc{ctx_, *postState_, pipelines_, samplers_, *graph_, frameInputs_, &frameInputsAtOutput_};
    post::ChainOutputs out = post::addPostChain(pc, post_);
    if (!req.debugView.empty()) out.ldr = addDebugView(req.debugView, req.width, req.height);
    addReadback(req, out);
    graph_->compile();
}

// ---- ambient visibility: the scene inputs' (AO), the request's, or none (1 everywhere)
ResourceId Renderer::addAmbientVisibility(const FrameRequest& req, const post::FrameInputs& surface) {
    if (req.ambientOcclusion) {  // render() uploads it
        ResourceId given = graph_->import("ao.given", *aoOverride_, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
        graph_->viewAs(given, graph::ViewAs::Gray);
        return given;
    }
    frameInputsScene_ = beforeLighting(frameInputs_, surface);
    post::PostContext pc{ctx_, *postState_, pipelines_, samplers_, *graph_, frameInputsScene_, nullptr};
    ResourceId v = post::addSceneInputs(pc, post_);
    return v >= 0 ? v : graph_->import("ao.none", gpu_->white, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
}

// FrameRequest::ambientOcclusion into aoOverride_ (made again when its size changes, which
// changes the graph's shape too).
// An image given in place of a pass's output (FrameRequest::ambientOcclusion, ::reflection):
// RGBA floats of exactly `size`, its first `channels` uploaded as half floats into `slot`, which is
// (re)made at that size. `what` and `of` name it and its size in the error.
static void uploadOverride(gpu::Context& ctx, std::unique_ptr<gpu::Image>& slot, const Image& v, glm::uvec2 size, uint32_t channels,
                           const char* what, const char* of) {
    if (v.type != Image::Type::F32 || v.f32.size() != size_t(v.width) * size_t(v.height) * 4 || uint32_t(v.width) != size.x ||
        uint32_t(v.height) != size.y)
        throw Error(what, fmt::format("the given image is not an RGBA float image of {} {}x{}", of, size.x, size.y));
    if (!slot || slot->desc().width != size.x || slot->desc().height != size.y) {
        vkDeviceWaitIdle(ctx.device());  // a frame in flight may still read the old one
        gpu::ImageDesc d;
        d.format = channels == 2 ? VK_FORMAT_R16G16_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
        d.width = size.x;
        d.height = size.y;
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        slot = std::make_unique<gpu::Image>(ctx, d);
    }
    std::vector<uint16_t> half(size_t(size.x) * size.y * channels);
    for (size_t i = 0; i < half.size(); ++i) half[i] = glm::packHalf1x16(v.f32[i / channels * 4 + i % channels]);
    gpu::uploadImage(ctx, *slot, std::span(reinterpret_cast<const uint8_t*>(half.data()), half.size() * 2));
}

void Renderer::uploadAmbientOcclusion(const Image& v, glm::uvec2 size) {
    uploadOverride(ctx_, aoOverride_, v, size, 2, "ambient occlusion", "the lit size");
}

void Renderer::uploadReflection(const Image& v, glm::uvec2 size) {
    uploadOverride(ctx_, reflectionOverride_, v, size, 4, "reflection", "the scene size");
}

// ---- debug view: any single-sample image, mapped for display, in place of the final image
ResourceId Renderer::addDebugView(const std::string& name, uint32_t w, uint32_t h) {
    graph::RenderGraph& gr = *graph_;
    gpu::Context* ctx = &ctx_;
    ResourceId src = debugViewSource(gr, name);
    if (src < 0 || gr.resource(src).samples != VK_SAMPLE_COUNT_1_BIT) {
        // Say which names this frame has: they depend on the scene (MSAA, shadows) and the effects.
        std::vector<std::string> names;
        for (size_t r = 0; r < gr.resourceCount(); ++r)
            if (gr.resource(ResourceId(r)).samples == VK_SAMPLE_COUNT_1_BIT) names.push_back(gr.resource(ResourceId(r)).name);
        throw Error("debug view",
                    fmt::format("{} '{}' in this frame; the single-sample images are: {}",
                                src < 0 ? "no resource named" : "cannot show the multisampled", name, fmt::join(names, ", ")));
    }
    // The shader's modes: 0 HDR colour, 1 display values, 2 depth, 3 normal, 4 alpha, 5 velocity, 6 grey.
    const graph::ResourceDecl& d = gr.resource(src);
    graph::ViewAs as = d.viewAs;
    if (as == graph::ViewAs::Auto)
        as = d.format == VK_FORMAT_R8G8B8A8_UNORM || d.format == VK_FORMAT_R8G8B8A8_SRGB ? graph::ViewAs::Display
             : d.format == VK_FORMAT_D32_SFLOAT || d.format == VK_FORMAT_R32_SFLOAT      ? graph::ViewAs::Depth
             : d.format == VK_FORMAT_R16G16_SFLOAT                                       ? graph::ViewAs::Normal
                                                                                         : graph::ViewAs::HdrColor;
    const uint32_t mode = as == graph::ViewAs::Display    ? 1u
                          : as == graph::ViewAs::Depth    ? 2u
                          : as == graph::ViewAs::Normal   ? 3u
                          : as == graph::ViewAs::Alpha    ? 4u
                          : as == graph::ViewAs::Velocity ? 5u
                          : as == graph::ViewAs::Gray     ? 6u
                                                          : 0u;
    using Push = shader::DebugViewPush;
    const bool ids = d.format == VK_FORMAT_R32_UINT || d.format == VK_FORMAT_R32G32B32A32_UINT;  // the visibility buffer's
    const gpu::Pipeline& pipe =
        pipelines_.compute({"render/debug_view.hlsl", ids ? "mainIds" : "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(Push));
    const float* ev = &debugExposure_;  // numeric: read when the pass runs, never a graph rebuild
    VkSampler point = samplers_.pointClamp.handle();
    ResourceId view = -1;
    gr.addPass("debug_view", PassKind::Compute, [&](graph::PassBuilder& b) {
          b.read(src);
          view = b.create("debug_view", w, h, VK_FORMAT_R8G8B8A8_UNORM, Usage::StorageWrite);
      }).execute([=, &pipe](graph::PassContext& p) {
        Push push{{w, h}, mode, 50.0f, std::exp2(*ev)};
        gpu::bindPipeline(p.cmd, pipe);
        gpu::Descriptors()
            .sampled(ids ? 3 : 0, p.image(src).view())
            .sampler(1, point)
            .storage(2, p.image(view).view())
            .push(*ctx, p.cmd, pipe);
        gpu::pushConstants(p.cmd, pipe, push);
        gpu::dispatch2D(p.cmd, w, h);
    });
    return view;
}

// ---- readback: the images the request asks for, copied to host-visible buffers
void Renderer::addReadback(const FrameRequest& req, const post::ChainOutputs& out) {
    graph::RenderGraph& gr = *graph_;
    const uint32_t w = req.width, h = req.height;
    ldrOut_ = req.readLdr ? out.ldr : -1;
    hdrOut_ = req.readHdr ? out.hdr : -1;
    auto hostRead = [&](size_t bytes) {
        return std::make_unique<gpu::Buffer>(gpu::Buffer::hostRead(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT));
    };
    if (req.readLdr) ldrReadback_ = hostRead(size_t(w) * h * 4);
    if (req.readHdr) hdrReadback_ = hostRead(size_t(w) * h * 8);
    resourceOut_ = -1;
    if (!req.readResource.empty()) {
        // Loud: a name that is not in this frame, or not readable as RGBA16F at the output size,
        // is an error naming it, never an empty result for the caller to index.
        ResourceId id = gr.find(req.readResource);
        if (id < 0) throw Error("read resource", fmt::format("no resource named '{}' in this frame", req.readResource));
        const graph::ResourceDecl& d = gr.resource(id);
        const size_t channels = d.format == VK_FORMAT_R16G16B16A16_SFLOAT ? 4
                                : d.format == VK_FORMAT_R16G16_SFLOAT     ? 2
                                : d.format == VK_FORMAT_R16_SFLOAT        ? 1
                                                                          : 0;
        if (!channels || d.width != w || d.height != h || d.samples != VK_SAMPLE_COUNT_1_BIT)
            throw Error("read resource", fmt::format("'{}' is not a single-sample RGBA16F, RG16F or R16F image of the output size {}x{}",
                                                     req.readResource, w, h));
        resourceOut_ = id;
        resourceChannels_ = channels;
        resourceReadback_ = hostRead(size_t(w) * h * 2 * resourceChannels_);
    }
    ResourceId ldrId = ldrOut_, hdrId = hdrOut_, resId = resourceOut_;
    gpu::Buffer* ldrBuf = ldrReadback_.get();
    gpu::Buffer* hdrBuf = hdrReadback_.get();
    gpu::Buffer* resBuf = resourceReadback_.get();
    gr.addPass(kReadbackPass, PassKind::Transfer, [&](graph::PassBuilder& b) {
          if (ldrId >= 0) b.read(ldrId, Usage::TransferSrc);
          if (hdrId >= 0) b.read(hdrId, Usage::TransferSrc);
          if (resId >= 0 && resId != hdrId) b.read(resId, Usage::TransferSrc);
          b.sideEffect();
      }).execute([=](graph::PassContext& p) {
        auto copy = [&](ResourceId id, gpu::Buffer* buf) {
            VkBufferImageCopy c{};
            c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            c.imageExtent = {w, h, 1};
            vkCmdCopyImageToBuffer(p.cmd, p.image(id).handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf->handle(), 1, &c);
        };
        if (ldrId >= 0) copy(ldrId, ldrBuf);
        if (hdrId >= 0) copy(hdrId, hdrBuf);
        if (resId >= 0) copy(resId, resBuf);
        gpu::memoryBarrier(p.cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                           VK_ACCESS_2_HOST_READ_BIT);
    });
}

std::string Renderer::graphText() const { return graph_ ? graph_->text() : std::string(); }
std::string Renderer::graphDot() const { return graph_ ? graph_->dot() : std::string(); }

std::vector<uint32_t> Renderer::luminanceHistogram() {
    gpu::Buffer* h = postState_->find("exposure.histogram");
    if (!h || post_.get<post::TonemapSettings>().exposureMode != post::ExposureMode::automatic) return {};
    gpu::Buffer host(ctx_, 256 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, 0, 256 * 4};
        vkCmdCopyBuffer(cmd, h->handle(), host.handle(), 1, &c);
    });
    const uint32_t* v = static_cast<const uint32_t*>(host.mapped());
    return {v, v + 256};
}

std::vector<std::string> Renderer::viewableResources() const {
    std::vector<std::string> names;
    if (!graph_) return names;
    const graph::Plan& plan = graph_->plan();
    for (size_t r = 0; r < plan.firstUse.size(); ++r) {
        const graph::ResourceDecl& d = graph_->resource(graph::ResourceId(r));
        if (plan.firstUse[r] >= 0 && d.samples == VK_SAMPLE_COUNT_1_BIT && d.name != "debug_view") names.push_back(d.name);
    }
    return names;
}

FrameResult Renderer::render(const FrameRequest& req) {
    FrameResult r;
    render(req, r);
    return r;
}

void Renderer::render(const FrameRequest& req, FrameResult& r) {
    using Clock = std::chrono::steady_clock;
    auto since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
    const Clock::time_point start = Clock::now();
    prepareFrame(req);
    r.timings.clear();
    r.gpuMs = r.readbackMs = 0.0;
    r.host = {};
    r.host.prepareMs = since(start);
    r.serialTiming = req.serialTiming;
    const Clock::time_point submitted = Clock::now();
    if (req.serialTiming) {
        r.timings = graph_->executeSerial();
    } else {
        ctx_.submitAndWait([&](VkCommandBuffer cmd) {
            const Clock::time_point t = Clock::now();
            graph_->execute(cmd);
            r.host.recordMs = since(t);
        });
        r.timings = graph_->timings();
    }
    r.host.waitMs = since(submitted) - r.host.recordMs;
    // The copy to the host is not part of drawing the frame (a window presents instead): apart.
    for (auto& t : r.timings) (t.name == kReadbackPass ? r.readbackMs : r.gpuMs) += t.ms;
    r.transientBytes = graph_->transientBytesAllocated();
    r.transientBytesWithoutAliasing = graph_->transientBytesWithoutAliasing();
    r.persistentBytes = ctx_.allocatedBytes() - r.transientBytes;
    const Clock::time_point copied = Clock::now();
    copyOutputs(req, r);
    r.host.copyMs = since(copied);
}

void Renderer::prepareFrame(const FrameRequest& req) {
    if (req.width == 0 || req.height == 0 || req.width > uint32_t(limits().maxOutputSize) || req.height > uint32_t(limits().maxOutputSize))
        throw Error("render", fmt::format("output size {}x{} is out of range (1..{})", req.width, req.height, limits().maxOutputSize));
    const RenderSettings& rs = scene_.render;
    if (rs.resolutionScale < 1.0f && !post::upscalingEffect(post_))
        throw Error("render.resolution_scale",
                    fmt::format("{} needs an effect that reconstructs the output size: enable post.taa (or set 1)", rs.resolutionScale));
    // The graph is rebuilt only when its shape changes (sizes, anti-aliasing, which effects run
    // and their variants); per-frame data (camera, lights, the flare's light) and every numeric
    // setting are read when the passes are recorded, each frame, from the latest values.
    const glm::uvec2 size = sceneSize(req, rs);
    std::string key = graphKey(req, size);
    // An effect that wants the projection jittered (TAA) adds its offset to the request's.
    FrameRequest jittered = req;
    jittered.jitter += post::chainJitter(post_, frameIndex_, rs.resolutionScale);
    updateFrameData(jittered);
    debugExposure_ = req.debugExposure;
    if (req.ambientOcclusion) {
        const uint32_t k = rs.aa == AntiAliasing::ssaa ? uint32_t(rs.ssaaFactor) : 1u;
        uploadAmbientOcclusion(*req.ambientOcclusion, size * k);
    }
    if (req.reflection) uploadReflection(*req.reflection, size);
    if (!graph_ || key != graphKey_) {
        graph_.reset();
        buildGraph(req);
        ++graphBuilds_;
        graphKey_ = key;
    }
    frameInputsAtOutput_ = atOutputSize(frameInputs_, req);  // this frame's values, for recording
    frameInputsScene_ = beforeLighting(frameInputs_, frameInputsScene_);
    if (spdlog::should_log(spdlog::level::debug)) log::debug("{}", graph_->text());
}

// What shapes the graph: a frame with another key builds a new one.
std::string Renderer::graphKey(const FrameRequest& req, glm::uvec2 size) const {
    const RenderSettings& rs = scene_.render;
    std::string key =
        fmt::format("{}x{}|{}x{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", req.width, req.height, size.x, size.y, nameOf(rs.aa), rs.msaaSamples,
                    rs.ssaaFactor, rs.shadowMapSize, req.readLdr, req.readHdr, post::chainShapeKey(post_), req.readResource, req.debugView,
                    req.ambientOcclusion != nullptr, req.reflection != nullptr, nameOf(rs.geometry));
    if (rs.planarReflection) key += fmt::format("|planar {} {}", rs.planarScale, rs.planarSamples);
    return key;
}

// The requested images, from the readback buffers into the result.
void Renderer::copyOutputs(const FrameRequest& req, FrameResult& r) const {
    if (ldrOut_ >= 0) {
        r.ldr.width = int(req.width);
        r.ldr.height = int(req.height);
        r.ldr.u8.resize(size_t(req.width) * req.height * 4);
        std::memcpy(r.ldr.u8.data(), ldrReadback_->mapped(), r.ldr.u8.size());
    }
    // Half floats, `channels` per pixel, to RGBA floats (absent channels 0), into `img`'s storage.
    auto halfImage = [&](const gpu::Buffer& b, size_t channels, Image& img) {
        img.width = int(req.width);
        img.height = int(req.height);
        img.type = Image::Type::F32;
        img.f32.assign(size_t(req.width) * req.height * 4, 0.0f);
        const uint16_t* h = static_cast<const uint16_t*>(b.mapped());
        for (size_t px = 0; px < size_t(req.width) * req.height; ++px)
            for (size_t c = 0; c < channels; ++c) img.f32[px * 4 + c] = glm::unpackHalf1x16(h[px * channels + c]);
    };
    if (ldrOut_ < 0) r.ldr = Image{};
    if (hdrOut_ >= 0) halfImage(*hdrReadback_, 4, r.hdr);
    else r.hdr = Image{};
    if (resourceOut_ >= 0) halfImage(*resourceReadback_, resourceChannels_, r.resource);
    else r.resource = Image{};
}

}  // namespace afterglow::render
