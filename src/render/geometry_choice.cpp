#include "render/geometry_choice.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <memory>

#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "render/renderer.h"
#include "render/visibility.h"

namespace afterglow::render {

Geometry fastestGeometry(const GeometryTimings& t) {
    Geometry best = Geometry::gbuffer;
    double bestMs = t.gbuffer;
    for (auto [g, ms] : {std::pair{Geometry::visibility, t.visibility}, std::pair{Geometry::compute, t.compute}})
        if (ms >= 0 && (bestMs < 0 || ms < bestMs)) best = g, bestMs = ms;
    return best;
}

namespace {

// The demo with `path`, or nullptr when the device cannot run it with these settings.
std::unique_ptr<Renderer> demoRenderer(gpu::Context& ctx, gpu::ShaderCompiler& sc, Scene& scene, Geometry path, bool msaa) {
    scene = parseScene(demoSceneDocument(), {});
    scene.render.geometry = path;
    if (!msaa) scene.render.aa = AntiAliasing::none;
    try {
        geometryPath(ctx, scene.render);
    } catch (const Error&) {
        return nullptr;  // a feature the path needs is missing
    }
    return std::make_unique<Renderer>(ctx, sc, scene);
}

double median(std::vector<double> v) {
    if (v.empty()) return -1;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
Json toJson(const GeometryTimings& t) { return {{"gbuffer", t.gbuffer}, {"visibility", t.visibility}, {"compute", t.compute}}; }

// The cached timings for this MSAA state, when the file holds them.
bool readCached(const std::filesystem::path& file, const char* key, GeometryTimings& t) {
    if (file.empty() || !std::filesystem::is_regular_file(file)) return false;
    try {
        Json j = Json::parse(readCacheText(file)).at(key).at("ms");
        t = {j.at("gbuffer").get<double>(), j.at("visibility").get<double>(), j.at("compute").get<double>()};
        return true;
    } catch (const std::exception& e) {
        log::warn("{}: ignored ({}); measuring again", file.string(), e.what());
        return false;
    }
}

void writeCached(const std::filesystem::path& file, const gpu::DeviceInfo& d, const char* key, const GeometryTimings& t,
                 const GeometryMeasure& m) {
    if (file.empty()) return;
    Json j = Json::object();
    try {
        if (std::filesystem::is_regular_file(file)) j = Json::parse(readCacheText(file));
    } catch (const std::exception&) { j = Json::object(); }
    j["device"] = d.name;
    j["driver"] = d.driver;
    j[key] = {{"choice", nameOf(fastestGeometry(t))}, {"ms", toJson(t)}, {"size", fmt::format("{}x{}", m.width, m.height)}};
    std::string text = j.dump(2) + "\n";
    writeCacheFile(file, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

}  // namespace

// The paths' frames are taken in turns, one of each per round, after every path has warmed up:
// a GPU's clocks still ramping after start (an idle H100 runs at a fraction of its boost clock)
// then slow every path alike instead of the first one measured.
GeometryTimings measureGeometryPaths(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const GeometryMeasure& m) {
    const std::array<Geometry, 3> paths{Geometry::gbuffer, Geometry::visibility, Geometry::compute};
    std::array<Scene, 3> scenes;
    std::array<std::unique_ptr<Renderer>, 3> renderers;
    std::array<std::vector<double>, 3> ms;
    FrameRequest req;
    req.width = m.width;
    req.height = m.height;
    req.readLdr = true;  // as bench: something must read the image, or the graph culls every pass
    req.serialTiming = ctx.info().type == "cpu";
    for (size_t k = 0; k < paths.size(); ++k) {
        renderers[k] = demoRenderer(ctx, sc, scenes[k], paths[k], msaa);
        for (int i = 0; renderers[k] && i < m.warmup; ++i) renderers[k]->render(req);
    }
    FrameResult frame;  // one result's image storage for every frame
    for (int i = 0; i < m.frames; ++i)
        for (size_t k = 0; k < paths.size(); ++k)
            if (renderers[k]) {
                renderers[k]->render(req, frame);
                ms[k].push_back(frame.gpuMs);
            }
    return {median(ms[0]), median(ms[1]), median(ms[2])};
}

std::filesystem::path geometryCacheFile(const gpu::DeviceInfo& device) {
    std::filesystem::path dir = userCacheDir("geometry");
    if (dir.empty()) return {};
    return dir / fmt::format("{:016x}.json", hash64(fmt::format("{}|{}|{}", device.name, device.driver, device.apiVersion)));
}

Geometry cachedGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const std::filesystem::path& file,
                        const GeometryMeasure& m) {
    const char* key = msaa ? "msaa" : "single_sample";
    GeometryTimings t;
    if (readCached(file, key, t)) return fastestGeometry(t);
    t = measureGeometryPaths(ctx, sc, msaa, m);
    writeCached(file, ctx.info(), key, t, m);
    auto ms = [](double v) { return v < 0 ? std::string("not run") : fmt::format("{:.3f} ms", v); };
    log::info("render.geometry = auto{}: {} on {} (the demo at {}x{}: gbuffer {}, visibility {}, compute {}; kept in {})",
              msaa ? " with MSAA" : "", nameOf(fastestGeometry(t)), ctx.info().name, m.width, m.height, ms(t.gbuffer), ms(t.visibility),
              ms(t.compute), file.empty() ? "no cache" : file.string());
    return fastestGeometry(t);
}

Geometry automaticGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa) {
    if (ctx.info().type == "cpu") return Geometry::gbuffer;
    return cachedGeometry(ctx, sc, msaa, geometryCacheFile(ctx.info()), GeometryMeasure{});
}

}  // namespace afterglow::render
