#include "render/geometry_choice.h"

#include <fmt/format.h>

#include <algorithm>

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

// The median GPU frame time of the demo drawn by `path`, or -1 when the device cannot run it.
double medianFrameMs(gpu::Context& ctx, gpu::ShaderCompiler& sc, Geometry path, bool msaa, const GeometryMeasure& m) {
    Scene scene = parseScene(demoSceneDocument(), {});
    scene.render.geometry = path;
    if (!msaa) scene.render.aa = AntiAliasing::none;
    try {
        geometryPath(ctx, scene.render);
    } catch (const Error&) {
        return -1;  // a feature the path needs is missing
    }
    Renderer r(ctx, sc, scene);
    FrameRequest req;
    req.width = m.width;
    req.height = m.height;
    req.readLdr = true;  // as bench: something must read the image, or the graph culls every pass
    req.serialTiming = ctx.info().type == "cpu";
    std::vector<double> ms;
    for (int i = 0; i < m.warmup + m.frames; ++i) {
        FrameResult f = r.render(req);
        if (i >= m.warmup) ms.push_back(f.gpuMs);
    }
    std::sort(ms.begin(), ms.end());
    return ms.empty() ? -1 : ms[ms.size() / 2];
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
    } catch (const std::exception&) {
        j = Json::object();
    }
    j["device"] = d.name;
    j["driver"] = d.driver;
    j[key] = {{"choice", nameOf(fastestGeometry(t))}, {"ms", toJson(t)}, {"size", fmt::format("{}x{}", m.width, m.height)}};
    std::string text = j.dump(2) + "\n";
    writeCacheFile(file, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

}  // namespace

GeometryTimings measureGeometryPaths(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const GeometryMeasure& m) {
    GeometryTimings t;
    t.gbuffer = medianFrameMs(ctx, sc, Geometry::gbuffer, msaa, m);
    t.visibility = medianFrameMs(ctx, sc, Geometry::visibility, msaa, m);
    t.compute = medianFrameMs(ctx, sc, Geometry::compute, msaa, m);
    return t;
}

std::filesystem::path geometryCacheFile(const gpu::DeviceInfo& device) {
    std::filesystem::path dir = userCacheDir("geometry");
    if (dir.empty()) return {};
    return dir / fmt::format("{:016x}.json", hash64(fmt::format("{}|{}|{}", device.name, device.driver, device.apiVersion)));
}

Geometry cachedGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa, const std::filesystem::path& file, const GeometryMeasure& m) {
    const char* key = msaa ? "msaa" : "single_sample";
    GeometryTimings t;
    if (readCached(file, key, t)) return fastestGeometry(t);
    t = measureGeometryPaths(ctx, sc, msaa, m);
    writeCached(file, ctx.info(), key, t, m);
    auto ms = [](double v) { return v < 0 ? std::string("not run") : fmt::format("{:.3f} ms", v); };
    log::info("render.geometry = auto{}: {} on {} (the demo at {}x{}: gbuffer {}, visibility {}, compute {}; kept in {})",
              msaa ? " with MSAA" : "", nameOf(fastestGeometry(t)), ctx.info().name, m.width, m.height, ms(t.gbuffer),
              ms(t.visibility), ms(t.compute), file.empty() ? "no cache" : file.string());
    return fastestGeometry(t);
}

Geometry automaticGeometry(gpu::Context& ctx, gpu::ShaderCompiler& sc, bool msaa) {
    if (ctx.info().type == "cpu") return Geometry::gbuffer;
    return cachedGeometry(ctx, sc, msaa, geometryCacheFile(ctx.info()), GeometryMeasure{});
}

}  // namespace afterglow::render
