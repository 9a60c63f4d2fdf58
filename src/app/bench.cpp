#include "app/bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>

#include "app/gpu_session.h"
#include "asset/camera_orbit.h"
#include "asset/scene.h"
#include "bench/copy_push.hlsli"
#include "core/error.h"
#include "core/file.h"
#include "core/memory.h"
#include "gpu/pipeline.h"
#include "gpu/shader.h"
#include "graph/graph.h"
#include "render/renderer.h"
#include "render/visibility.h"

namespace afterglow::bench {

Stats stats(std::vector<double> v) {
    Stats s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto rank = [&](double q) { return v[std::min(v.size() - 1, size_t(std::ceil(q * double(v.size()))) - (q > 0 ? 1 : 0))]; };
    s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    s.p10 = rank(0.10);
    s.p90 = rank(0.90);
    return s;
}

// A pass of the post stack: its name is a registered effect's, or starts with one and a dot
// (post/registry.h names passes so), whatever the scene passes are called.
bool isPostPass(const std::string& n) { return post::findEffect(n.substr(0, n.find('.'))) != nullptr; }

std::vector<PassReport> reportPasses(const std::vector<PassSamples>& passes, double bytesPerSecond) {
    std::vector<PassReport> out;
    for (const PassSamples& p : passes) {
        PassReport r;
        r.name = p.name;
        r.ms = stats(p.ms);
        r.bytes = p.bytes;
        r.floorMs = bytesPerSecond > 0 ? double(p.bytes) / bytesPerSecond * 1e3 : 0.0;
        r.xFloor = r.floorMs > 0 ? r.ms.median / r.floorMs : 0.0;
        out.push_back(r);
    }
    return out;
}

Json toJson(const Stats& s) { return {{"median", s.median}, {"p10", s.p10}, {"p90", s.p90}}; }

Json toJson(const PassReport& r) {
    return {{"name", r.name}, {"ms", toJson(r.ms)}, {"bytes", r.bytes}, {"floor_ms", r.floorMs}, {"x_floor", r.xFloor}};
}

namespace {

// The passes that make the G-buffer on each geometry path (render/visibility.h), the shadow map apart.
constexpr const char* kGeometryPasses = "gbuffer|visibility|compute_raster";

// The message of the Error `f` throws, "" when none.
std::string errorMessage(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) { return e.what(); }
    return "";
}

using Clock = std::chrono::steady_clock;

// Bytes per second of a compute copy over an RGBA16F image of w×h, from GPU timestamps.
std::pair<double, double> measureBandwidth(gpu::Context& ctx, gpu::PipelineCache& pipes, uint32_t w, uint32_t h, int frames, bool serial) {
    gpu::ImageDesc d;
    d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    d.width = w;
    d.height = h;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image src(ctx, d);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, src, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkClearColorValue c{{0.25f, 0.5f, 0.75f, 1.0f}};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &c, 1, &range);
        gpu::imageBarrier(cmd, src, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    });
    const gpu::Pipeline& pipe = pipes.compute({"bench/copy.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(shader::CopyPush));
    graph::RenderGraph g(ctx);
    graph::ResourceId in = g.import("copy.src", src, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL), out = -1;
    g.addPass("copy", graph::PassKind::Compute, [&](graph::PassBuilder& b) {
         b.read(in);
         out = b.create("copy.dst", w, h, VK_FORMAT_R16G16B16A16_SFLOAT, graph::Usage::StorageWrite);
         b.sideEffect();
     }).execute([&](graph::PassContext& p) {
        gpu::bindPipeline(p.cmd, pipe);
        gpu::Descriptors().sampled(0, p.image(in).view()).storage(1, p.image(out).view()).push(ctx, p.cmd, pipe);
        gpu::pushConstants(p.cmd, pipe, shader::CopyPush{{w, h}});
        gpu::dispatch2D(p.cmd, w, h);
    });
    g.compile();
    std::vector<double> ms;
    for (int i = 0; i < frames + 2; ++i) {
        if (serial) {
            double t = g.executeSerial().at(0).ms;
            if (i >= 2) ms.push_back(t);
        } else {
            ctx.submitAndWait([&](VkCommandBuffer cmd) { g.execute(cmd); });
            if (i >= 2) ms.push_back(g.timings().at(0).ms);
        }
    }
    double median = stats(ms).median;
    double bytes = 2.0 * double(w) * h * 8.0;
    return {median, median > 0 ? bytes / (median * 1e-3) : 0.0};
}

struct FrameSeries {
    std::vector<PassSamples> passes;
    std::vector<double> gpuMs, wallMs, readbackMs;
    std::vector<double> prepareMs, recordMs, waitMs, copyMs;  // FrameResult::host
    render::FrameResult last;
    // After warm-up, half-way and after the last frame: growth in the second half means a leak;
    // the first half may still see drivers' lazy one-time allocations.
    uint64_t rssStart = 0, rssHalf = 0, rssEnd = 0, heapHalf = 0, heapEnd = 0, deviceStart = 0, deviceEnd = 0;
    // Heap in use every `heapEvery` frames (and after the last): a leak grows it in every interval,
    // a driver's one-time pool allocation in one.
    int heapEvery = 1;
    std::vector<uint64_t> heapSamples;
    // What afterglow itself holds (core/memory.h), sampled with the heap: the leak measure.
    std::vector<uint64_t> ownedBytes, ownedBlocks;
    int64_t objectsStart = 0, objectsEnd = 0;  // live GPU objects of the wrappers
    void sample() {
        heapSamples.push_back(heapInUseBytes());
        OwnedHeap o = ownedHeap();
        ownedBytes.push_back(o.bytes);
        ownedBlocks.push_back(o.blocks);
    }
};

FrameSeries measure(render::Renderer& r, uint32_t w, uint32_t h, int warmup, int frames, bool serial, gpu::Context& ctx, float orbit) {
    render::FrameRequest req;
    req.serialTiming = serial;
    req.width = w;
    req.height = h;
    req.readLdr = true;  // the image must go somewhere, or the graph culls every pass (like a present)
    int frameNo = 0;
    auto next = [&]() -> render::FrameRequest& {
        // --orbit: motion for the effects that read it (motion blur, TAA).
        if (orbit != 0.0f) req.camera = orbitedCamera(r.scene().camera, orbit * float(frameNo));
        ++frameNo;
        return req;
    };
    FrameSeries s;
    for (int i = 0; i < warmup; ++i) s.last = r.render(next());
    // Everything the loop stores is reserved first, so the heap samples see the renderer alone.
    s.wallMs.reserve(size_t(frames));
    s.gpuMs.reserve(size_t(frames));
    for (auto* v : {&s.readbackMs, &s.prepareMs, &s.recordMs, &s.waitMs, &s.copyMs}) v->reserve(size_t(frames));
    for (auto& t : s.last.timings) s.passes.push_back({t.name, t.bytes, {}});
    for (auto& p : s.passes) p.ms.reserve(size_t(frames));
    s.heapEvery = std::max(1, frames / 50);
    for (auto* v : {&s.heapSamples, &s.ownedBytes, &s.ownedBlocks}) v->reserve(size_t(frames / s.heapEvery + 2));
    s.objectsStart = ctx.liveObjects();
    s.rssStart = currentRssBytes();
    s.deviceStart = ctx.allocatedBytes();
    render::FrameResult f = s.last;  // its image storage, reused by every frame
    for (int i = 0; i < frames; ++i) {
        if (i % s.heapEvery == 0) s.sample();
        if (i == frames / 2) {
            s.rssHalf = currentRssBytes();
            s.heapHalf = heapInUseBytes();
        }
        render::FrameRequest& thisFrame = next();
        auto t0 = Clock::now();
        r.render(thisFrame, f);
        s.wallMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        s.gpuMs.push_back(f.gpuMs);
        s.readbackMs.push_back(f.readbackMs);
        s.prepareMs.push_back(f.host.prepareMs);
        s.recordMs.push_back(f.host.recordMs);
        s.waitMs.push_back(f.host.waitMs);
        s.copyMs.push_back(f.host.copyMs);
        if (s.passes.empty())
            for (auto& t : f.timings) s.passes.push_back({t.name, t.bytes, {}});
        for (size_t k = 0; k < f.timings.size() && k < s.passes.size(); ++k) s.passes[k].ms.push_back(f.timings[k].ms);
    }
    if (frames > 0) s.last = std::move(f);
    s.rssEnd = currentRssBytes();
    s.heapEnd = heapInUseBytes();
    s.sample();
    s.objectsEnd = ctx.liveObjects();
    s.deviceEnd = ctx.allocatedBytes();
    return s;
}

// Median over frames of the summed time of the passes whose names start with any of `prefixes`
// ("a|b" lists several).
double medianOf(const FrameSeries& s, const std::string& prefixes) {
    std::vector<double> per(s.gpuMs.size(), 0.0);
    auto matches = [&](const std::string& name) {
        for (size_t a = 0, b; a <= prefixes.size(); a = b + 1) {
            b = prefixes.find('|', a);
            if (b == std::string::npos) b = prefixes.size();
            if (name.rfind(prefixes.substr(a, b - a), 0) == 0) return true;
        }
        return false;
    };
    for (const PassSamples& p : s.passes)
        if (matches(p.name))
            for (size_t i = 0; i < p.ms.size(); ++i) per[i] += p.ms[i];
    return stats(per).median;
}

std::pair<uint32_t, uint32_t> parseResolution(const std::string& r) {
    unsigned w = 0, h = 0;
    char x = 0;
    if (std::sscanf(r.c_str(), "%u%c%u", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w == 0 || h == 0 || w > 16384 || h > 16384)
        throw Error("--resolutions", fmt::format("'{}' is not WIDTHxHEIGHT (1..16384)", r));
    return {w, h};
}

Scene sceneWith(const Options& o, std::vector<std::string> extra) {
    std::vector<std::string> ov = o.overrides;
    ov.insert(ov.end(), extra.begin(), extra.end());
    return loadScene(o.scene, ov, o.camera);
}

// One bench run's machine, options and timing mode, and its steps.
struct BenchRun {
    const Options& o;
    gpu::Context& ctx;
    gpu::ShaderCompiler& compiler;
    gpu::PipelineCache& benchPipes;
    bool serial;

    using Config = std::pair<std::string, std::function<void(post::ChainSettings&)>>;

    Json header() const {
        Json report;
        std::time_t now = std::time(nullptr);
        char date[32];
        std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
        report["date"] = date;
        report["device"] = ctx.info().name;
        report["driver"] = ctx.info().driver;
        report["device_type"] = ctx.info().type;
        report["scene"] = o.scene;
        report["command"] = o.commandLine;
        report["frames"] = o.frames;
        report["orbit_degrees_per_frame"] = o.orbit;
        report["warmup"] = o.warmup;
        report["overrides"] = o.overrides;
        report["effects"] = o.effects.empty() ? "scene" : o.effects;
        report["timing"] = serial ? "serial wall time per pass (each pass submitted alone)" : "GPU timestamps";
        return report;
    }

    // Every pass at one resolution, its floor, the post stack's sum and the soak's memory samples.
    Json resolution(render::Renderer& renderer, uint32_t w, uint32_t h) {
        auto [copyMs, bps] = measureBandwidth(ctx, benchPipes, w, h, o.frames, serial);
        FrameSeries s = measure(renderer, w, h, o.warmup, o.frames, serial, ctx, o.orbit);
        std::vector<PassReport> passes = reportPasses(s.passes, bps);
        double postMs = 0, postFloor = 0;
        Json pj = Json::array();
        for (const PassReport& p : passes) {
            pj.push_back(toJson(p));
            if (isPostPass(p.name)) postMs += p.ms.median, postFloor += p.floorMs;
        }
        Json rj;
        rj["width"] = w;
        rj["height"] = h;
        rj["bandwidth"] = {{"copy_ms", copyMs}, {"bytes_per_s", bps}};
        // gpu_ms: the frame's passes without the copy to the host, which readback_ms times (a
        // window presents instead); wall_ms: render() on the host, that copy's reading included.
        rj["frame"] = {
            {"gpu_ms", toJson(stats(s.gpuMs))}, {"wall_ms", toJson(stats(s.wallMs))}, {"readback_ms", toJson(stats(s.readbackMs))}};
        // Where the wall time beyond the GPU's goes (render::FrameResult::HostTimes).
        rj["host"] = {{"prepare_ms", toJson(stats(s.prepareMs))},
                      {"record_ms", toJson(stats(s.recordMs))},
                      {"submit_to_done_ms", toJson(stats(s.waitMs))},
                      {"copy_out_ms", toJson(stats(s.copyMs))}};
        rj["passes"] = pj;
        rj["soak"] = {{"frames", o.frames},
                      {"host_rss_start_bytes", s.rssStart},
                      {"host_rss_half_bytes", s.rssHalf},
                      {"host_rss_end_bytes", s.rssEnd},
                      {"heap_in_use_half_bytes", s.heapHalf},
                      {"heap_in_use_end_bytes", s.heapEnd},
                      {"heap_sample_every_frames", s.heapEvery},
                      {"heap_in_use_samples_bytes", s.heapSamples},
                      {"device_bytes_start", s.deviceStart},
                      {"device_bytes_end", s.deviceEnd},
                      {"owned_heap_counted", ownedHeapCounted()},
                      {"owned_heap_samples_bytes", s.ownedBytes},
                      {"owned_heap_blocks_samples", s.ownedBlocks},
                      {"gpu_objects_start", s.objectsStart},
                      {"gpu_objects_end", s.objectsEnd}};
        rj["post_stack"] = {{"median_ms", postMs}, {"floor_ms", postFloor}, {"x_floor", postFloor > 0 ? postMs / postFloor : 0.0}};
        rj["memory"] = {{"transient_bytes", s.last.transientBytes},
                        {"transient_bytes_without_aliasing", s.last.transientBytesWithoutAliasing},
                        {"persistent_bytes", s.last.persistentBytes},
                        {"device_total_bytes", s.last.transientBytes + s.last.persistentBytes},
                        {"host_peak_rss_bytes", peakRssBytes()}};
        printResolution(w, h, s, passes, bps, postMs, postFloor);
        return rj;
    }

    static void printResolution(uint32_t w, uint32_t h, const FrameSeries& s, const std::vector<PassReport>& passes, double bps,
                                double postMs, double postFloor) {
        Stats fs = stats(s.gpuMs), ws = stats(s.wallMs), rs = stats(s.readbackMs);
        std::printf("\n%ux%u  frame GPU %.3f ms (p10 %.3f, p90 %.3f) + readback %.3f ms, wall %.3f ms; copy floor %.1f GB/s\n", w, h,
                    fs.median, fs.p10, fs.p90, rs.median, ws.median, bps / 1e9);
        std::printf("  host: prepare %.3f ms, record %.3f ms, submit to done %.3f ms, copy out %.3f ms (medians)\n",
                    stats(s.prepareMs).median, stats(s.recordMs).median, stats(s.waitMs).median, stats(s.copyMs).median);
        std::printf("  %-22s %10s %10s %10s %10s %8s\n", "pass", "median ms", "p10", "p90", "floor ms", "x floor");
        for (const PassReport& p : passes)
            std::printf("  %-22s %10.3f %10.3f %10.3f %10.4f %8.1f\n", p.name.c_str(), p.ms.median, p.ms.p10, p.ms.p90, p.floorMs,
                        p.xFloor);
        std::printf("  post stack %.3f ms = %.1f x its floor (%.4f ms); device memory %.1f MiB (transient %.1f, %.1f without aliasing)\n",
                    postMs, postFloor > 0 ? postMs / postFloor : 0.0, postFloor,
                    (s.last.transientBytes + s.last.persistentBytes) / 1048576.0, s.last.transientBytes / 1048576.0,
                    s.last.transientBytesWithoutAliasing / 1048576.0);
    }

    // One comparison: each configuration in its own renderer, the time of the passes `prefix`
    // names. `renderOverrides[i]`: space-separated scene assignments for configuration i.
    Json compare(const std::string& what, const std::string& prefix, const std::vector<Config>& cfgs,
                 const std::vector<std::string>& renderOverrides, uint32_t w, uint32_t h) {
        Json results = Json::array();
        double first = 0;
        for (size_t i = 0; i < cfgs.size(); ++i) {
            std::vector<std::string> ov;
            if (!renderOverrides.empty())
                for (size_t a = 0, b; a < renderOverrides[i].size(); a = b + 1) {
                    b = renderOverrides[i].find(' ', a);
                    if (b == std::string::npos) b = renderOverrides[i].size();
                    ov.push_back(renderOverrides[i].substr(a, b - a));
                }
            Scene sc = sceneWith(o, ov);
            render::Renderer r(ctx, compiler, sc);
            if (!o.effects.empty()) post::applyEffectList(r.postSettings(), o.effects);
            cfgs[i].second(r.postSettings());
            FrameSeries s = measure(r, w, h, o.warmup, o.frames, serial, ctx, o.orbit);
            double ms = medianOf(s, prefix), frame = stats(s.gpuMs).median;
            if (i == 0) first = ms;
            results.push_back(
                {{"variant", cfgs[i].first}, {"ms", ms}, {"frame_ms", frame}, {"ratio_to_first", first > 0 ? ms / first : 0.0}});
            std::printf("  %-28s %-10s %9.3f ms  (x%.2f)  frame %.3f ms\n", what.c_str(), cfgs[i].first.c_str(), ms,
                        first > 0 ? ms / first : 0.0, frame);
        }
        return {{"comparison", what}, {"passes", prefix + "*"}, {"results", results}};
    }

    // Each registered effect's methods against each other, then the geometry passes by MSAA.
    Json variants(uint32_t w, uint32_t h) {
        Json out = Json::array();
        std::printf("\nvariants at %ux%u (median GPU ms of the effect's passes)\n", w, h);
        for (const post::Effect& e : post::effects()) {
            if (!e.comparison.bench || e.variants().size() < 2) continue;
            std::vector<Config> cfgs;
            for (const std::string& v : e.variants())
                cfgs.push_back({v, [&e, v](post::ChainSettings& c) { post::selectVariant(e, c.at(e.name), v); }});
            out.push_back(compare(e.comparison.note.empty() ? e.name : e.name + " (" + e.comparison.note + ")", e.name, cfgs, {}, w, h));
        }
        std::vector<Config> aa{{"none", [](post::ChainSettings&) {}}};
        std::vector<std::string> aaOv{"render.aa=none"};
        const auto& lim = ctx.properties().limits;
        VkSampleCountFlags counts = lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts;
        for (int n : {2, 4, 8})
            if (counts & VkSampleCountFlags(n)) {
                aa.push_back({fmt::format("msaa{}", n), [](post::ChainSettings&) {}});
                aaOv.push_back(fmt::format("render.aa=msaa render.msaa_samples={}", n));
            }
        out.push_back(compare("geometry (gbuffer+lighting)", "gbuffer|lighting", aa, aaOv, w, h));
        out.push_back(geometryComparison(w, h));
        return out;
    }

    // The scene with `n` copies of one model spread over the floor: `model` a scene-file model
    // entry (path and node), its footprint scaled to fit a side of the grid.
    Scene gridScene(const Json& model, int n, const RenderSettings& render) {
        Json doc = sceneDocument(o.scene);
        Json models = Json::array();
        int side = int(std::ceil(std::sqrt(double(n))));
        for (int i = 0; i < n; ++i) {
            Json m = model;
            m["origin"] = "bottom_center";
            m["scale"] = m.value("scale", 1.0) * 2.5 / side;
            m["position"] = {(i % side - (side - 1) / 2.0) * 8.0 / side, 0.0, (i / side) * 8.0 / side - 2.0};
            models.push_back(m);
        }
        doc["models"] = models;
        Scene s = parseScene(doc, "");
        s.render = render;
        return s;
    }

    // One row of the scaling table: the geometry passes' time (the path's raster and resolve, the
    // shadow map apart) and the frame's, and the triangles drawn per second of the geometry passes.
    Json scalingRow(const RenderSettings& render, const std::string& name, const Json& model, int n) {
        Scene s = gridScene(model, n, render);
        const std::string path = nameOf(render.geometry);
        size_t tris = 0;
        for (const Instance& in : s.instances) tris += s.meshes[size_t(in.mesh)].indices.size() / 3;
        render::Renderer r(ctx, compiler, s);
        if (!o.effects.empty()) post::applyEffectList(r.postSettings(), o.effects);
        FrameSeries fs = measure(r, scalingWidth, scalingHeight, o.warmup, o.frames, serial, ctx, o.orbit);
        double g = medianOf(fs, kGeometryPasses), frame = stats(fs.gpuMs).median;
        std::printf("  %-10s %3d %-7s %9zu triangles: geometry %8.3f ms (%7.1f Mtri/s), frame %8.3f ms\n", path.c_str(), n, name.c_str(),
                    tris, g, g > 0 ? double(tris) / g / 1e3 : 0.0, frame);
        return {{"geometry", path},
                {"model", name},
                {"instances", n},
                {"triangles", tris},
                {"geometry_ms", g},
                {"frame_ms", frame},
                {"triangles_per_second", g > 0 ? double(tris) / (g * 1e-3) : 0.0}};
    }

    // Frame and geometry time as the triangle count grows, per geometry path: 1, 8 and 64 teapots
    // over the scene, then (with --dragon) 1, 4 and 12 Stanford dragons (871k triangles each, to
    // 10.5M).
    Json scaling(uint32_t w, uint32_t h) {
        scalingWidth = w, scalingHeight = h;
        std::printf("\nscaling with triangles at %ux%u\n", w, h);
        Json sc = Json::array();
        const Json teapot = {{"path", "/usr/share/assimp/models/Collada/teapot_instancenodes.DAE"}, {"node", "Teapot01-node"}};
        for (const RenderSettings& render : geometryPaths()) {
            for (int n : {1, 8, 64}) sc.push_back(scalingRow(render, "teapot", teapot, n));
            if (!o.dragon.empty())
                for (int n : {1, 4, 12}) sc.push_back(scalingRow(render, "dragon", {{"path", o.dragon}}, n));
        }
        return sc;
    }

    // The bench scene's render settings (its --set overrides applied) once per geometry path that
    // this device and those settings take (compute needs 64-bit buffer atomics, and multisampled
    // storage images with MSAA).
    std::vector<RenderSettings> geometryPaths() const {
        std::vector<RenderSettings> out;
        const RenderSettings base = sceneWith(o, {}).render;  // one load of the scene
        for (Geometry g : {Geometry::gbuffer, Geometry::visibility, Geometry::compute}) {
            RenderSettings rs = base;
            rs.geometry = g;
            if (errorMessage([&] { render::geometryPath(ctx, rs); }).empty()) out.push_back(rs);
        }
        return out;
    }

    // The geometry paths against each other on the bench's scene.
    Json geometryComparison(uint32_t w, uint32_t h) {
        std::vector<Config> cfgs;
        std::vector<std::string> ov;
        for (const RenderSettings& rs : geometryPaths()) {
            cfgs.push_back({nameOf(rs.geometry), [](post::ChainSettings&) {}});
            ov.push_back(std::string("render.geometry=") + nameOf(rs.geometry));
        }
        return compare("geometry path (render.geometry)", kGeometryPasses, cfgs, ov, w, h);
    }

    uint32_t scalingWidth = 0, scalingHeight = 0;
};

}  // namespace

int run(const Options& o) {
    std::vector<std::pair<uint32_t, uint32_t>> sizes;
    for (const std::string& r : o.resolutions) sizes.push_back(parseResolution(r));
    if (sizes.empty()) throw Error("--resolutions", "no resolution given");
    Scene scene = sceneWith(o, {});
    app::GpuSession gpu(o.gpu);
    gpu::Context& ctx = gpu.ctx;
    if (!ctx.timestampsSupported()) throw Error("vulkan", fmt::format("{} has no GPU timestamps", ctx.info().name));
    gpu::ShaderCompiler& compiler = gpu.compiler;
    gpu::PipelineCache benchPipes(ctx, compiler);
    BenchRun b{o, ctx, compiler, benchPipes, o.timing == "serial" || (o.timing == "auto" && ctx.info().type == "cpu")};

    Json report = b.header();
    std::printf("afterglow bench: %s on %s (%s); timing: %s\n", o.scene.c_str(), ctx.info().name.c_str(), ctx.info().driver.c_str(),
                b.serial ? "serial wall time per pass" : "GPU timestamps");
    Json resolutions = Json::array();
    {
        std::unique_ptr<render::Renderer> renderer = gpu.renderer(scene, o.effects);
        report["settings"] = {{"render", writeSettings(scene.render)}, {"post", post::writeChainSettings(renderer->postSettings())}};
        for (auto [w, h] : sizes) resolutions.push_back(b.resolution(*renderer, w, h));
        report["geometry"] = nameOf(renderer->geometry());  // render.geometry's path, `auto` resolved
    }
    report["resolutions"] = resolutions;
    auto [w0, h0] = sizes.front();
    if (o.variants) report["variants"] = b.variants(w0, h0);
    if (o.scaling) report["scaling"] = b.scaling(w0, h0);
    report["host_peak_rss_bytes"] = peakRssBytes();
    report["device_peak_bytes"] = ctx.peakAllocatedBytes();
    gpu.checkValidation();
    if (!o.output.empty()) {
        writeFileAtomic(o.output, report.dump(2) + "\n");
        std::printf("\nwrote %s\n", o.output.c_str());
    }
    return 0;
}

}  // namespace afterglow::bench
