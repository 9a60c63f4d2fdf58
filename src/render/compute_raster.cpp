#include "render/compute_raster.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace afterglow::render {

using graph::PassKind;
using graph::ResourceId;
using graph::Usage;

// One target's persistent buffers (the graph tracks images only): the per-pixel words, the
// large-triangle queue, the (tile, triangle) pairs and the counters. Re-made when the size changes.
struct ComputeRasterTarget {
    gpu::Buffer raster, large, pairs, counters;
    uint32_t width = 0, height = 0, wordBytes = 0, largeCapacity = 0, pairCapacity = 0;
};

// The scene's clusters (built from its meshes on first use) and a target for each pass (the
// camera's ids, the mirrored view's, the shadow map, the back faces), so no two passes share a
// buffer within a frame.
struct ComputeRasterState {
    gpu::Buffer clusters, instanceBounds;
    uint32_t clusterCount = 0;
    ComputeRasterTarget camera, mirror, shadow, back;
};

namespace {

// shaders/render/compute_raster.glsl's push-constant block.
struct Push {
    uint32_t width, height;
    uint32_t clusterCount;
    uint32_t largeCapacity, pairCapacity;
    float guard;
    uint32_t pad0 = 0, pad1 = 0;
};

constexpr uint32_t kClusterTriangles = 128;  // the setup stage's workgroup size
// The bin and tile stages run a fixed grid of workgroups that stride over the queue and the pair
// list, rather than an indirect dispatch: their lengths are known only on the GPU, an indirect
// dispatch would need one more dispatch to turn them into group counts, and the pair list can
// outgrow the 65535 workgroups a dimension guarantees. The grids fill an H100 (132 SMs) several
// times over; on lavapipe an idle workgroup costs microseconds. The bin stage's groups take one
// triangle each at a time.
constexpr uint32_t kBinGroups = 512, kTileGroups = 1024;

// A cluster as the shader reads it: (instance, first triangle in its mesh, count, 0), box min, max.
struct ClusterGpu {
    uint32_t instance, firstTriangle, count, pad;
    glm::vec4 lo, hi;
};

struct Box {
    glm::vec3 lo{std::numeric_limits<float>::max()}, hi{std::numeric_limits<float>::lowest()};
    void add(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
};

// Each mesh's clusters of kClusterTriangles consecutive triangles with their object-space boxes.
std::vector<std::vector<ClusterGpu>> meshClusters(const Scene& scene) {
    std::vector<std::vector<ClusterGpu>> out(scene.meshes.size());
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        uint32_t tris = uint32_t(mesh.indices.size() / 3);
        for (uint32_t first = 0; first < tris; first += kClusterTriangles) {
            uint32_t n = std::min(kClusterTriangles, tris - first);
            Box b;
            for (uint32_t i = first * 3; i < (first + n) * 3; ++i) b.add(mesh.vertices[mesh.indices[i]].position);
            out[m].push_back({0, first, n, 0, glm::vec4(b.lo, 0), glm::vec4(b.hi, 0)});
        }
    }
    return out;
}

// Every instance's clusters, and each instance's mesh box (the union of its clusters').
void uploadClusters(gpu::Context& ctx, const Scene& scene, ComputeRasterState& st) {
    std::vector<std::vector<ClusterGpu>> perMesh = meshClusters(scene);
    std::vector<ClusterGpu> all;
    std::vector<glm::vec4> bounds;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        Box b;
        for (ClusterGpu c : perMesh[size_t(scene.instances[i].mesh)]) {
            b.add(c.lo), b.add(c.hi);
            c.instance = uint32_t(i);
            all.push_back(c);
        }
        bounds.push_back(glm::vec4(b.lo, 0)), bounds.push_back(glm::vec4(b.hi, 0));
    }
    st.clusterCount = uint32_t(all.size());
    if (all.empty()) all.push_back({});
    if (bounds.empty()) bounds.resize(2);
    st.clusters = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(all.data()), all.size() * sizeof(ClusterGpu)},
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    st.instanceBounds = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(bounds.data()), bounds.size() * sizeof(glm::vec4)},
                                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

ComputeRasterState& state(ScenePassContext& sp) {
    if (!sp.gpu.computeRaster) {
        sp.gpu.computeRaster = std::make_shared<ComputeRasterState>();
        uploadClusters(sp.ctx, sp.scene, *sp.gpu.computeRaster);
    }
    return *sp.gpu.computeRaster;
}

// Sizes the target for w×h words of `wordBytes` (a pixel's: all its samples'). The queue and
// pair list are sized for the usual overdraw; what does not fit is rasterized by its own thread
// (slower, never lost).
void ensureTarget(gpu::Context& ctx, ComputeRasterTarget& t, uint32_t w, uint32_t h, uint32_t wordBytes) {
    if (t.width == w && t.height == h && t.wordBytes == wordBytes) return;
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    const uint64_t pixels = uint64_t(w) * h;
    t.largeCapacity = uint32_t(std::max<uint64_t>(4096, pixels / 32));
    t.pairCapacity = uint32_t(std::max<uint64_t>(16384, pixels / 4));
    t.raster = gpu::Buffer(ctx, pixels * wordBytes, usage, false);
    t.large = gpu::Buffer(ctx, uint64_t(t.largeCapacity) * 64, usage, false);
    t.pairs = gpu::Buffer(ctx, uint64_t(t.pairCapacity) * 8, usage, false);
    t.counters = gpu::Buffer(ctx, 16, usage, false);
    t.width = w, t.height = h, t.wordBytes = wordBytes;
}

// What a pass rasterizes (compute_raster.glsl's TARGET): a view's ids and depth, the shadow map,
// or the camera's back faces.
enum class Target { ids = 0, shadow = 1, back = 2 };

struct RasterPipelines {
    const gpu::Pipeline *setup, *bin, *tile, *unpack;
};

RasterPipelines rasterPipelines(gpu::PipelineCache& cache, const gpu::DeviceInfo& device, Target target, uint32_t samples) {
    std::string snapped = depthFromSnappedVertices(device) ? "1" : "0";
    auto stage = [&](int s) {
        return &cache.compute({"render/compute_raster.glsl",
                               "main",
                               VK_SHADER_STAGE_COMPUTE_BIT,
                               {{"STAGE", std::to_string(s)},
                                {"TARGET", std::to_string(int(target))},
                                {"SAMPLES", std::to_string(samples)},
                                {"SNAPPED_DEPTH", snapped}}},
                              sizeof(Push));
    };
    return {stage(0), stage(1), stage(2), target == Target::ids ? stage(3) : nullptr};
}

// What one recording needs, captured by value in the pass's execute function.
struct RasterJob {
    gpu::Context* ctx;
    const SceneGpu* sg;
    const ViewBuffers* view;  // the frame constants and instance matrices it draws with
    const ComputeRasterState* st;
    const ComputeRasterTarget* target;
    RasterPipelines pipes;
    Push push;
};

RasterJob makeJob(ScenePassContext& sp, const ComputeRasterTarget& t, Target target, uint32_t samples = 1) {
    ComputeRasterState& st = state(sp);
    // Clip x and y at ±guard·w: window coordinates then stay within ±2^21 pixels, fixed point
    // within ±2^29, and the 64-bit edge functions cannot overflow.
    float guard = float(1u << 21) / float(std::max(t.width, t.height));
    Push push{t.width, t.height, st.clusterCount, t.largeCapacity, t.pairCapacity, guard};
    // The shadow map and the back faces are the camera's frame's (its shadowFromView, its matrices).
    const ViewBuffers* view = target == Target::ids ? &sp.buffers() : &sp.gpu.camera;
    return {&sp.ctx, &sp.gpu, view, &st, &t, rasterPipelines(sp.pipelines, sp.ctx.info(), target, samples), push};
}

void bindStage(const RasterJob& j, VkCommandBuffer cmd, const gpu::Pipeline& p, VkImageView id = VK_NULL_HANDLE,
               VkImageView depth = VK_NULL_HANDLE) {
    gpu::bindPipeline(cmd, p);
    gpu::Descriptors d;
    d.uniform(0, j.view->frameUbo.handle())
        .buffer(1, j.view->instances.handle())
        .buffer(2, j.sg->draws.handle())
        .buffer(3, j.sg->indices.handle())
        .buffer(4, j.sg->vertices.handle())
        .buffer(5, j.st->clusters.handle())
        .buffer(6, j.st->instanceBounds.handle())
        .buffer(7, j.target->raster.handle())
        .buffer(8, j.target->large.handle())
        .buffer(9, j.target->pairs.handle())
        .buffer(10, j.target->counters.handle());
    if (id) d.storage(11, id).storage(12, depth);
    d.push(*j.ctx, cmd, p);
    gpu::pushConstants(cmd, p, j.push);
}

void computeToCompute(VkCommandBuffer cmd) {
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

// Clear, setup, bin, tile; the words are complete for compute reads after it.
void recordRaster(const RasterJob& j, VkCommandBuffer cmd) {
    // The previous frame's reads (unpack, the shadow copy) and writes come before the clear.
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                       VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cmd, j.target->raster.handle(), 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(cmd, j.target->counters.handle(), 0, VK_WHOLE_SIZE, 0);
    gpu::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                       VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    const uint32_t n = j.push.clusterCount;
    if (n > 0) {
        bindStage(j, cmd, *j.pipes.setup);
        uint32_t x = std::min(n, 65535u);
        vkCmdDispatch(cmd, x, (n + x - 1) / x, 1);
    }
    computeToCompute(cmd);
    bindStage(j, cmd, *j.pipes.bin);
    vkCmdDispatch(cmd, kBinGroups, 1, 1);
    computeToCompute(cmd);
    bindStage(j, cmd, *j.pipes.tile);
    vkCmdDispatch(cmd, kTileGroups, 1, 1);
    computeToCompute(cmd);
}

void requireSupport(const gpu::Context& ctx) {
    std::string missing;
    if (!computeRasterSupported(ctx, &missing))
        throw Error("render.geometry", fmt::format("compute needs the Vulkan feature {}, which {} lacks", missing, ctx.info().name));
}

}  // namespace

// Measured against each device's own depth pass (tests/render/compute_raster_test.cpp): NVIDIA's
// (driver 580, H200) agrees with the plane through the snapped vertices, lavapipe's with the one
// through the unsnapped vertices; each is off by ~1e-3 relative on small far triangles with the
// other. Devices not measured yet take lavapipe's, the one the Vulkan spec's wording suggests
// ("Basic Polygon Rasterization": attributes interpolated from the vertices' framebuffer positions).
bool depthFromSnappedVertices(const gpu::DeviceInfo& device) { return device.driverId == VK_DRIVER_ID_NVIDIA_PROPRIETARY; }

std::string computeRasterMissing(bool shaderInt64, bool bufferInt64Atomics) {
    if (!shaderInt64) return "shaderInt64";
    if (!bufferInt64Atomics) return "shaderBufferInt64Atomics";
    return "";
}

bool computeRasterSupported(const gpu::Context& ctx, std::string* missing) {
    std::string m = computeRasterMissing(ctx.shaderInt64(), ctx.bufferInt64Atomics());
    if (missing) *missing = m;
    return m.empty();
}

void checkTriangleIdBudget(uint64_t drawnTriangles) {
    constexpr uint64_t kMaxIds = 0xffffffffull - 1;  // id = 1 + triangle, and ~id must not be 0
    if (drawnTriangles > kMaxIds)
        throw Error("render.geometry",
                    fmt::format("the scene draws {} triangles; the visibility buffer's 32-bit ids allow {}", drawnTriangles, kMaxIds));
}

VisibilityImages addComputeRasterPass(ScenePassContext& sp, const FrameShape& f) {
    requireSupport(sp.ctx);
    checkTriangleIdBudget(sp.gpu.drawnTriangles);
    const uint32_t w = f.renderWidth, h = f.renderHeight, samples = uint32_t(f.samples);
    if (samples != 1 && samples != 2 && samples != 4 && samples != 8)
        throw Error("render.msaa_samples", fmt::format("{} samples: render.geometry = compute takes 2, 4 or 8", samples));
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(sp.ctx.physicalDevice(), &props);
    if (samples > 1 && !(props.limits.storageImageSampleCounts & samples))
        throw Error("render.msaa_samples",
                    fmt::format("{}× MSAA with render.geometry = compute needs {}-sample storage images, which {} lacks", samples, samples,
                                sp.ctx.info().name));
    ComputeRasterState& st = state(sp);
    ComputeRasterTarget& target = sp.view == &sp.gpu.mirror ? st.mirror : st.camera;
    ensureTarget(sp.ctx, target, w, h, 8 * samples);
    const RasterJob job = makeJob(sp, target, Target::ids, samples);
    const VkSampleCountFlagBits count = f.samples;
    VisibilityImages vis;
    sp.graph
        .addPass(sp.name("compute_raster"), PassKind::Compute,
                 [&](graph::PassBuilder& b) {
                     vis.id = b.create(sp.name("visibility.id"), w, h, kVisibilityIdFormat, Usage::StorageWrite, 1, count);
                     vis.depth = b.create(sp.name("gbuffer.depth"), w, h, VK_FORMAT_R32_SFLOAT, Usage::StorageWrite, 1, count);
                     b.viewAs(vis.depth, graph::ViewAs::Depth);
                 })
        .execute([=](graph::PassContext& p) {
            recordRaster(job, p.cmd);
            bindStage(job, p.cmd, *job.pipes.unpack, p.image(vis.id).view(), p.image(vis.depth).view());
            gpu::dispatch2D(p.cmd, w, h);
        });
    return vis;
}

// A depth-only pass `name` into the w × h D32 image `image`: rasterize, then copy the words,
// which are D32's bits already (comparison and depth sampling need a depth format).
static ResourceId addDepthOnlyPass(ScenePassContext& sp, ComputeRasterTarget& target, Target what, const char* name, const char* image,
                                   uint32_t w, uint32_t h) {
    requireSupport(sp.ctx);
    ensureTarget(sp.ctx, target, w, h, 4);
    const RasterJob job = makeJob(sp, target, what);
    ResourceId out = -1;
    sp.graph.addPass(name, PassKind::Compute, [&](graph::PassBuilder& b) { out = b.create(image, w, h, kDepthFormat, Usage::TransferDst); })
        .execute([=](graph::PassContext& p) {
            recordRaster(job, p.cmd);
            gpu::memoryBarrier(p.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                               VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
            VkBufferImageCopy c{};
            c.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
            c.imageExtent = {w, h, 1};
            vkCmdCopyBufferToImage(p.cmd, job.target->raster.handle(), p.image(out).handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &c);
        });
    return out;
}

ResourceId addComputeShadowPass(ScenePassContext& sp, uint32_t size) {
    SceneGpu& g = sp.gpu;
    if (!g.hasShadow) return sp.graph.import("shadow.none", g.noShadow, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    return addDepthOnlyPass(sp, state(sp).shadow, Target::shadow, "compute_shadow", "shadow.map", size, size);
}

ResourceId addComputeBackDepthPass(ScenePassContext& sp, const FrameShape& f) {
    return addDepthOnlyPass(sp, state(sp).back, Target::back, "back_depth", "back_depth.depth", f.width, f.height);
}

ComputeRasterCounters readComputeRasterCounters(gpu::Context& ctx, const SceneGpu& g, bool shadow) {
    ComputeRasterCounters out;
    if (!g.computeRaster) return out;
    const ComputeRasterTarget& t = shadow ? g.computeRaster->shadow : g.computeRaster->camera;
    if (!t.counters.handle()) return out;
    gpu::Buffer staging(ctx, 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, 0, 16};
        vkCmdCopyBuffer(cmd, t.counters.handle(), staging.handle(), 1, &c);
    });
    const uint32_t* v = static_cast<const uint32_t*>(staging.mapped());
    return {v[0], v[1], v[2], v[3]};
}

std::vector<uint64_t> readComputeRasterWords(gpu::Context& ctx, const SceneGpu& g) {
    if (!g.computeRaster || !g.computeRaster->camera.raster.handle()) return {};
    const ComputeRasterTarget& t = g.computeRaster->camera;
    const VkDeviceSize bytes = uint64_t(t.width) * t.height * t.wordBytes;
    gpu::Buffer staging = gpu::Buffer::hostRead(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, 0, bytes};
        vkCmdCopyBuffer(cmd, t.raster.handle(), staging.handle(), 1, &c);
    });
    const uint64_t* v = static_cast<const uint64_t*>(staging.mapped());
    return std::vector<uint64_t>(v, v + bytes / 8);
}

}  // namespace afterglow::render
