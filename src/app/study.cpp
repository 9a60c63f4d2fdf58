#include "app/study.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>

#include "analysis/metrics.h"
#include "analysis/raytrace.h"
#include "analysis/report.h"
#include "app/gpu_session.h"
#include "app/temporal_study.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "gpu/shader.h"
#include "post/ssr.h"
#include "render/renderer.h"

namespace afterglow::study {

namespace {

struct Config {
    std::string name, group, reference;
    std::vector<std::string> renderOverrides;        // scene-level (anti-aliasing)
    std::function<void(post::ChainSettings&)> post;  // post-chain settings
};

// The chain settings of an --effects list ("none", "all", "tonemap,fxaa").
std::function<void(post::ChainSettings&)> effects(const std::string& list) {
    return [list](post::ChainSettings& s) { post::applyEffectList(s, list); };
}

// Each effect alone, all, all but each, and each effect's variants: all from the registry.
void effectConfigurations(std::vector<Config>& c) {
    const std::vector<std::string> names = post::effectNames();
    c.push_back({"baseline", "baseline", "", {}, effects("none")});
    for (const std::string& fx : names) c.push_back({fx + " alone", "alone", "baseline", {}, effects(fx)});
    c.push_back({"all", "all", "baseline", {}, effects("all")});
    for (const std::string& fx : names) {
        std::string list;
        for (const std::string& o : names)
            if (o != fx) list += (list.empty() ? "" : ",") + o;
        c.push_back({"all but " + fx, "all_but", "all", {}, effects(list)});
    }
    // Variants, each in the full chain, measured against the full chain and (methods of one
    // effect) against each other.
    for (const post::Effect& e : post::effects()) {
        std::vector<std::string> variants = e.variants();
        for (size_t i = 0; i < variants.size(); ++i) {
            bool previous = i > 0 && e.comparison.reference == post::VariantComparison::Reference::Previous;
            std::string name = e.name + "=" + variants[i], v = variants[i], fx = e.name;
            c.push_back({name, "variant", previous ? e.name + "=" + variants[i - 1] : "all", {}, [fx, v](post::ChainSettings& s) {
                             post::applyEffectList(s, "all");
                             post::selectVariant(*post::findEffect(fx), s.at(fx), v);
                         }});
        }
    }
}

std::vector<Config> configurations(const gpu::Context& ctx) {
    std::vector<Config> c;
    effectConfigurations(c);
    // Geometric anti-aliasing against the frame supersampled 16×; tone mapping only.
    auto aa = effects("tonemap");
    c.push_back({"aa reference (ssaa 4x4)", "reference", "", {"render.aa=ssaa", "render.ssaa_factor=4"}, aa});
    c.push_back({"aa none", "aa", "aa reference (ssaa 4x4)", {"render.aa=none"}, aa});
    c.push_back({"ssaa 2x2", "aa", "aa reference (ssaa 4x4)", {"render.aa=ssaa", "render.ssaa_factor=2"}, aa});
    const auto& lim = ctx.properties().limits;
    VkSampleCountFlags counts = lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts;
    for (int n : {2, 4, 8})
        if (counts & VkSampleCountFlags(n))
            c.push_back({fmt::format("msaa {}x", n),
                         "aa",
                         "aa reference (ssaa 4x4)",
                         {"render.aa=msaa", fmt::format("render.msaa_samples={}", n)},
                         aa});
    c.push_back({"fxaa", "aa", "aa reference (ssaa 4x4)", {"render.aa=none"}, effects("tonemap,fxaa")});
    return c;
}

Camera orbit(const Camera& c, int index) {
    if (index == 0) return c;
    // Alternate sides, 20° apart, about the target's vertical axis.
    float angle = glm::radians(20.0f * float((index + 1) / 2) * (index % 2 ? 1.0f : -1.0f));
    glm::vec3 d = c.position - c.target;
    Camera o = c;
    o.position = c.target + glm::vec3(glm::rotate(glm::mat4(1.0f), angle, {0, 1, 0}) * glm::vec4(d, 0.0f));
    return o;
}

void progress(size_t done, size_t total, const std::string& what) {
    int width = 30, filled = int(double(done) / double(total) * width);
    std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), done, total, what.c_str());
    if (done == total) std::fprintf(stderr, "\n");
}

// One study run: its machine, the base scene and chain, the report it fills, and its steps.
struct StudyRun {
    const Options& o;
    const Scene& base;
    gpu::Context& ctx;
    gpu::ShaderCompiler& compiler;
    bool serial;
    post::ChainSettings baseChain;
    analysis::StudyReport report;
    size_t done = 0, total = 0;
    // One renderer per distinct scene-level setting, reused across post configurations.
    std::map<std::string, std::pair<std::unique_ptr<Scene>, std::unique_ptr<render::Renderer>>> renderers;

    void header() {
        report.scene = o.scene;
        report.device = ctx.info().name;
        report.driver = ctx.info().driver;
        report.commandLine = o.commandLine;
        report.width = o.width;
        report.height = o.height;
        report.pixelsPerDegree = o.pixelsPerDegree;
        report.timing = serial ? "serial wall time per pass (CPU device)" : "GPU timestamps";
        std::time_t now = std::time(nullptr);
        char date[32];
        std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
        report.date = date;
    }

    std::pair<std::unique_ptr<Scene>, std::unique_ptr<render::Renderer>>& rendererFor(const std::vector<std::string>& renderOverrides) {
        auto& slot = renderers[fmt::format("{}", fmt::join(renderOverrides, " "))];
        if (!slot.second) {
            std::vector<std::string> ov = o.overrides;
            ov.insert(ov.end(), renderOverrides.begin(), renderOverrides.end());
            slot.first = std::make_unique<Scene>(loadScene(o.scene, ov));
            slot.second = std::make_unique<render::Renderer>(ctx, compiler, *slot.first);
        }
        return slot;
    }

    // The second of two frames: the first builds pipelines and settles auto exposure one step.
    render::FrameResult renderTwice(render::Renderer& r, const Camera& camera, const std::string& readResource = "") {
        render::FrameRequest req;
        req.width = uint32_t(o.width);
        req.height = uint32_t(o.height);
        req.camera = camera;
        req.serialTiming = serial;
        req.readResource = readResource;
        r.render(req);
        return r.render(req);
    }

    static void compare(analysis::StudyEntry& e, const analysis::StudyEntry& ref, double ppd, int w, int h) {
        e.psnr = analysis::psnr(e.image, ref.image);
        e.ssim = analysis::ssim(e.image, ref.image);
        analysis::FlipResult fl = analysis::flip(ref.image, e.image, ppd);
        e.flip = fl.mean;
        e.flipMap = analysis::colourMap(fl.map, w, h);
        e.diffMap = analysis::differenceHeatmap(e.image, ref.image);
    }

    // Every configuration from one camera, each against its reference.
    void configurationsFrom(const std::string& camName, const Camera& camera, const std::vector<Config>& configs,
                            std::map<std::string, size_t>& index) {
        for (const Config& c : configs) {
            progress(done, total, camName + " " + c.name);
            auto& slot = rendererFor(c.renderOverrides);
            render::Renderer& r = *slot.second;
            r.postSettings() = baseChain;
            c.post(r.postSettings());
            render::FrameResult f = renderTwice(r, camera);
            analysis::StudyEntry e;
            e.camera = camName;
            e.name = c.name;
            e.group = c.group;
            e.reference = c.reference;
            e.image = std::move(f.ldr);
            e.gpuMs = f.gpuMs;
            for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
            e.settings = {{"render", writeSettings(slot.first->render)}, {"post", post::writeChainSettings(r.postSettings())}};
            if (!c.reference.empty()) compare(e, report.entries.at(index.at(c.reference)), o.pixelsPerDegree, o.width, o.height);
            index[c.name] = report.entries.size();
            report.entries.push_back(std::move(e));
            ++done;
        }
    }

    // Reflections: each SSR variant's reflection against the ray-traced one (Embree), on the
    // reflective pixels only.
    void reflectionsFrom(const std::string& camName, const Camera& camera) {
        progress(done, total, camName + " ray-traced reflections");
        auto rtStart = std::chrono::steady_clock::now();
        analysis::ReflectionReference rt = analysis::traceReflections(base, camera, o.width, o.height);
        double rtMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - rtStart).count();
        analysis::StudyEntry truth;
        truth.camera = camName;
        truth.name = "reflections, ray traced";
        truth.group = "ssr_reference";
        truth.image = analysis::displayEncode(rt.reflection);
        truth.settings = {{"method",
                           "Embree 3 ray tracing on the CPU: mirror reflection of each reflective pixel's camera ray, shaded with the "
                           "renderer's lighting model and ray-traced shadows"},
                          {"cpu_ms", rtMs}};
        report.entries.push_back(truth);
        ++done;
        for (const std::string& variant : post::findEffect("ssr")->variants()) {
            progress(done, total, camName + " ssr " + variant + " vs ray traced");
            render::Renderer& r = *rendererFor({}).second;
            r.postSettings() = baseChain;
            post::applyEffectList(r.postSettings(), "ssr");
            parseChoice(variant, r.postSettings().get<post::SsrSettings>().variant);
            render::FrameResult f = renderTwice(r, camera, "ssr.reflection");
            Image refl = f.resource;
            size_t missed = 0, reflective = 0;
            for (size_t i = 0; i < rt.reflectivity.size(); ++i) {
                if (rt.reflectivity[i] <= 0) {
                    for (int k = 0; k < 4; ++k) refl.f32[i * 4 + size_t(k)] = 0;
                    continue;
                }
                ++reflective;
                if (refl.f32[i * 4 + 3] < 0.5f) ++missed;  // SSR fell back to the environment here
            }
            analysis::StudyEntry e;
            e.camera = camName;
            e.name = fmt::format("ssr={} reflections", variant);
            e.group = "ssr_vs_ray_traced";
            e.reference = truth.name;
            e.image = analysis::displayEncode(refl);
            // PSNR and FLIP over the reflective pixels only.
            e.psnr = analysis::psnrMasked(e.image, truth.image, rt.reflectivity);
            e.ssim = analysis::ssim(e.image, truth.image);
            analysis::FlipResult fl = analysis::flip(truth.image, e.image, o.pixelsPerDegree);
            e.flip = analysis::maskedMean(fl.map, rt.reflectivity);
            e.flipMap = analysis::colourMap(fl.map, o.width, o.height);
            e.diffMap = analysis::differenceHeatmap(e.image, truth.image);
            e.gpuMs = f.gpuMs;
            for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
            e.settings = {{"post", post::writeChainSettings(r.postSettings())},
                          {"reflective_pixels", reflective},
                          {"ssr_fallback_fraction", reflective ? double(missed) / double(reflective) : 0.0}};
            report.entries.push_back(std::move(e));
            ++done;
        }
    }

    // Every anti-aliasing method along an orbit of the scene's camera (app/temporal_study.h).
    void temporal() {
        TemporalOptions t;
        t.scene = o.scene;
        t.overrides = o.overrides;
        t.width = o.width;
        t.height = o.height;
        t.frames = o.temporalFrames;
        t.degreesPerFrame = o.temporalDegreesPerFrame;
        t.pixelsPerDegree = o.pixelsPerDegree;
        t.serialTiming = serial;
        report.temporalFrames = t.frames;
        report.temporalMeasured = temporalMeasuredFrames(t.frames);
        report.temporalPath = fmt::format("the scene's camera orbiting its target at {}° a frame, the scene's time at {} frames a second",
                                          t.degreesPerFrame, t.fps);
        report.temporal = temporalStudy(ctx, compiler, t, [&](const std::string& what) {
            progress(done, total, what);
            ++done;
        });
    }

    void write() {
        progress(done, total, "writing report");
        if (ctx.validationEnabled() && ctx.validationMessages() > 0)
            throw Error("validation", fmt::format("{} validation message(s); see the log above", ctx.validationMessages()));
        std::filesystem::path dir(o.output);
        writeFileAtomic(dir / "results.json", analysis::toJson(report).dump(2) + "\n");
        writeFileAtomic(dir / "results.csv", analysis::toCsv(report));
        writeFileAtomic(dir / "index.html", analysis::toHtml(report));
        std::printf("wrote %s/index.html, results.json, results.csv (%zu configurations)\n", o.output.c_str(), report.entries.size());
    }
};

}  // namespace

int run(const Options& o) {
    if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
        throw Error("study", fmt::format("size {}x{} out of range (16..8192)", o.width, o.height));
    if (o.cameras < 1 || o.cameras > 16) throw Error("--cameras", "1..16");
    if (o.temporalFrames == 1)
        throw Error("--temporal-frames", "1: flicker compares a frame with the one before it (0 skips the part, else 2..240)");
    Scene base = loadScene(o.scene, o.overrides);  // validates everything before the GPU starts
    app::GpuSession gpu(o.gpu);
    StudyRun s{o, base, gpu.ctx, gpu.compiler, gpu.ctx.info().type == "cpu", post::readChainSettings(base.post, o.scene), {}};
    s.header();
    std::vector<Config> configs = configurations(gpu.ctx);
    s.total = (configs.size() + 3) * size_t(o.cameras) + (o.temporalFrames > 0 ? temporalSteps(gpu.ctx) : 0);
    for (int cam = 0; cam < o.cameras; ++cam) {
        std::string camName = fmt::format("cam{}", cam);
        Camera camera = orbit(base.camera, cam);
        std::map<std::string, size_t> index;
        s.configurationsFrom(camName, camera, configs, index);
        s.reflectionsFrom(camName, camera);
    }
    if (o.temporalFrames > 0) s.temporal();
    gpu.checkValidation();
    s.write();
    return 0;
}

}  // namespace afterglow::study
