#include "app/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <optional>

#include "afterglow_commit.h"
#include "analysis/metrics.h"
#include "analysis/raytrace.h"
#include "analysis/report.h"
#include "app/ao_reference.h"
#include "app/gpu_session.h"
#include "app/lens_study.h"
#include "app/study_shard.h"
#include "app/temporal_study.h"
#include "asset/camera_orbit.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "gpu/shader.h"
#include "post/ao.h"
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
    return orbitedCamera(c, 20.0f * float((index + 1) / 2) * (index % 2 ? 1.0f : -1.0f));
}

void progress(size_t done, size_t total, const std::string& what) {
    int width = 30, filled = int(double(done) / double(total) * width);
    std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), done, total, what.c_str());
    if (done == total) std::fprintf(stderr, "\n");
}

// ---- ambient occlusion helpers

// Visibility as 8-bit grey, v·255 with no transfer curve: what the debug view of ao.visibility
// shows, so PSNR and FLIP measure the map as one sees it there.
Image greyImage(const std::vector<float>& v, int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.u8.resize(size_t(w) * size_t(h) * 4, 255);
    for (size_t i = 0; i < v.size(); ++i)
        for (size_t c = 0; c < 3; ++c) img.u8[i * 4 + c] = uint8_t(std::lround(std::clamp(v[i], 0.0f, 1.0f) * 255.0f));
    return img;
}

// Channel c of an RGBA float image (a read-back graph resource).
std::vector<float> channel(const Image& rgba, size_t c) {
    std::vector<float> out(size_t(rgba.width) * size_t(rgba.height));
    for (size_t i = 0; i < out.size(); ++i) out[i] = rgba.f32[i * 4 + c];
    return out;
}

std::string aoLabel(const std::string& variant, bool half) { return "ao=" + variant + (half ? ", half resolution" : ""); }

// The AO passes' time: every pass the effect adds is named "ao.*".
double aoMs(const render::FrameResult& f) {
    double ms = 0;
    for (const auto& t : f.timings)
        if (t.name.rfind("ao.", 0) == 0) ms += t.ms;
    return ms;
}

size_t coveredPixels(const analysis::AmbientOcclusionReference& rt) {
    return size_t(std::count_if(rt.coverage.begin(), rt.coverage.end(), [](float c) { return c > 0; }));
}

// One study run: its machine, the base scene and chain, the report it fills, and its steps.
struct StudyRun {
    const Options& o;
    const std::string& scenePath;  // the scene file this run studies
    const Scene& base;
    gpu::Context& ctx;
    gpu::ShaderCompiler& compiler;
    bool serial;
    post::ChainSettings baseChain;
    analysis::StudyReport report;
    size_t done = 0, total = 0;
    // One renderer per distinct scene-level setting, reused across post configurations.
    std::map<std::string, std::pair<std::unique_ptr<Scene>, std::unique_ptr<render::Renderer>>> renderers;

    std::pair<std::unique_ptr<Scene>, std::unique_ptr<render::Renderer>>& rendererFor(const std::vector<std::string>& renderOverrides) {
        auto& slot = renderers[fmt::format("{}", fmt::join(renderOverrides, " "))];
        if (!slot.first) {
            std::vector<std::string> ov = o.overrides;
            ov.insert(ov.end(), renderOverrides.begin(), renderOverrides.end());
            slot.first = std::make_unique<Scene>(loadScene(scenePath, ov));
        }
        if (!slot.second) slot.second = std::make_unique<render::Renderer>(ctx, compiler, *slot.first);
        return slot;
    }

    // The second of two frames: the first builds pipelines and settles auto exposure one step.
    render::FrameResult renderTwice(render::Renderer& r, const Camera& camera, const std::string& readResource = "",
                                    const Image* ambientOcclusion = nullptr, const Image* reflection = nullptr) {
        render::FrameRequest req = request(camera, readResource, ambientOcclusion, reflection);
        r.render(req);
        return r.render(req);
    }
    render::FrameRequest request(const Camera& camera, const std::string& readResource = "", const Image* ambientOcclusion = nullptr,
                                 const Image* reflection = nullptr) const {
        render::FrameRequest req;
        req.width = uint32_t(o.width);
        req.height = uint32_t(o.height);
        req.camera = camera;
        req.serialTiming = serial;
        req.readResource = readResource;
        req.ambientOcclusion = ambientOcclusion;
        req.reflection = reflection;
        return req;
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
    static size_t reflectionSteps() { return 3 + 2 * (post::findEffect("ssr")->variants().size() + 1); }
    void reflectionsFrom(const std::string& camName, const Camera& camera) {
        progress(done, total, camName + " ray-traced reflections");
        auto rtStart = std::chrono::steady_clock::now();
        analysis::ReflectionReference rt = analysis::traceReflections(base, camera, o.width, o.height, true);
        double rtMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - rtStart).count();
        analysis::StudyEntry truth;
        truth.camera = camName;
        truth.name = "reflections, ray traced";
        truth.group = "ssr_reference";
        truth.image = analysis::displayEncode(rt.reflection);
        truth.settings = {
            {"method", "Embree 3 ray tracing on the CPU: " + std::to_string(analysis::kGlossySamples) +
                           " reflected rays per reflective pixel drawn from its GGX lobe (the mirror "
                           "ray below roughness 0.02), averaged with weight n·l and shaded with the renderer's lighting model and "
                           "ray-traced shadows"},
            {"cpu_ms", rtMs}};
        report.entries.push_back(truth);
        ++done;
        planarPixels_ = planarPixels(camera);
        reflectionBounds(camName, rt, truth);
        for (const std::string& variant : post::findEffect("ssr")->variants()) reflectionVariant(camName, camera, rt, truth, variant);
        reflectionVariant(camName, camera, rt, truth, "hiz", post::SsrGlossy::stochastic);
        finalFramesWithReflections(camName, camera, rt);
    }

    // The frames a stochastic reflection is averaged over: more than TAA's 10 even frames
    // (post::kAccumulatedFrames), as its exponential history holds about 19.
    static constexpr int kStochasticFrames = 16;
    // The mean of resource `name` over the next `frames` frames.
    Image meanOfFrames(render::Renderer& r, const Camera& camera, const std::string& name, int frames) {
        Image sum;
        const render::FrameRequest req = request(camera, name);
        for (int k = 0; k < frames; ++k) {
            Image one = r.render(req).resource;
            if (k == 0) sum = std::move(one);
            else
                for (size_t i = 0; i < sum.f32.size(); ++i) sum.f32[i] += one.f32[i];
        }
        for (float& v : sum.f32) v /= float(frames);
        return sum;
    }

    // Per pixel, 1 where the planar reflection gives the reflection (render/planar_reflection.h),
    // 0 elsewhere; empty when the scene has none.
    std::vector<float> planarPixels_;
    std::vector<float> planarPixels(const Camera& camera) {
        if (!base.render.planarReflection) return {};
        render::Renderer& r = *rendererFor({}).second;
        r.postSettings() = baseChain;
        post::applyEffectList(r.postSettings(), "ssr");  // its one reader: without it the graph culls the planar passes
        Image planar = renderTwice(r, camera, "planar.reflection").resource;
        std::vector<float> mask(planar.f32.size() / 4);
        for (size_t i = 0; i < mask.size(); ++i) mask[i] = planar.f32[i * 4 + 3] >= 0.0f ? 1.0f : 0.0f;
        return mask;
    }

    // PSNR and FLIP of e's image against the ray-traced reflection over the reflective pixels
    // only; returns, when the scene has a planar reflection, the FLIP over its pixels and over the
    // other reflective ones.
    Json compareReflective(analysis::StudyEntry& e, const analysis::StudyEntry& truth, const analysis::ReflectionReference& rt) const {
        e.psnr = analysis::psnrMasked(e.image, truth.image, rt.reflectivity);
        e.ssim = analysis::ssim(e.image, truth.image);
        analysis::FlipResult fl = analysis::flip(truth.image, e.image, o.pixelsPerDegree);
        e.flip = analysis::maskedMean(fl.map, rt.reflectivity);
        e.flipMap = analysis::colourMap(fl.map, o.width, o.height);
        e.diffMap = analysis::differenceHeatmap(e.image, truth.image);
        if (planarPixels_.size() != rt.reflectivity.size()) return Json::object();
        std::vector<float> on(rt.reflectivity.size()), off(on.size());
        for (size_t i = 0; i < on.size(); ++i) {
            on[i] = rt.reflectivity[i] > 0 && planarPixels_[i] > 0 ? 1.0f : 0.0f;
            off[i] = rt.reflectivity[i] > 0 && planarPixels_[i] <= 0 ? 1.0f : 0.0f;
        }
        return {{"flip_planar_pixels", analysis::maskedMean(fl.map, on)},
                {"flip_other_reflective_pixels", analysis::maskedMean(fl.map, off)}};
    }

    // Two bounds on what SSR can reach in this view, each against the reference: the reference
    // traced again with other rays (its own noise: the floor of every comparison) and those rays
    // as a perfect screen-space tracer sees them (ReflectionReference::screenSpaceBound).
    void reflectionBounds(const std::string& camName, const analysis::ReflectionReference& rt, const analysis::StudyEntry& truth) {
        auto bound = [&](const char* name, const Image& image, const char* method) {
            analysis::StudyEntry e;
            e.camera = camName;
            e.name = name;
            e.group = "ssr_vs_ray_traced";
            e.reference = truth.name;
            e.image = analysis::displayEncode(image);
            e.settings = compareReflective(e, truth, rt);
            e.settings["method"] = method;
            report.entries.push_back(std::move(e));
        };
        bound("reflections, ray traced again", rt.secondDraw, "the reference with an independent draw of rays: its own noise");
        bound("reflections, screen-space bound", rt.screenSpaceBound,
              "an independent draw of the reference's rays, each hit the camera sees shaded toward the camera (the "
              "frame's pixel) and every other ray the environment: a perfect screen-space tracer");
    }

    // The name of an SSR variant with a glossy method other than the chain's: "hiz stochastic".
    static std::string ssrName(const std::string& variant, std::optional<post::SsrGlossy> glossy) {
        return glossy ? variant + " " + std::string(nameOf(*glossy)) : variant;
    }
    // Sets the SSR variant (and the glossy method, if given) of r's chain.
    static void setSsr(render::Renderer& r, const std::string& variant, std::optional<post::SsrGlossy> glossy) {
        post::SsrSettings& ssr = r.postSettings().get<post::SsrSettings>();
        parseChoice(variant, ssr.variant);
        if (glossy) ssr.glossyMethod = *glossy;
    }

    // One SSR variant's reflection against the ray-traced one, on the reflective pixels, with
    // its fall-back fraction and (from ssr.statistics) its steps per ray.
    void reflectionVariant(const std::string& camName, const Camera& camera, const analysis::ReflectionReference& rt,
                           const analysis::StudyEntry& truth, const std::string& variant,
                           std::optional<post::SsrGlossy> glossy = std::nullopt) {
        progress(done, total, camName + " ssr " + ssrName(variant, glossy) + " vs ray traced");
        render::Renderer& r = *rendererFor({}).second;
        r.postSettings() = baseChain;
        // Stochastic rays are meant to be accumulated (glossy_method = auto takes them under
        // TAA): measured as the mean of the frames TAA's history holds, the pattern turning.
        const bool stochastic = glossy == post::SsrGlossy::stochastic;
        post::applyEffectList(r.postSettings(), stochastic ? "ssr,taa" : "ssr");
        setSsr(r, variant, glossy);
        render::FrameResult f = renderTwice(r, camera, "ssr.reflection");
        Image refl = stochastic ? meanOfFrames(r, camera, "ssr.reflection", kStochasticFrames) : f.resource;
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
        e.name = fmt::format("ssr={} reflections", ssrName(variant, glossy));
        e.group = "ssr_vs_ray_traced";
        e.reference = truth.name;
        e.image = analysis::displayEncode(refl);
        e.settings = compareReflective(e, truth, rt);
        e.gpuMs = f.gpuMs;
        for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
        e.settings.update({{"post", post::writeChainSettings(r.postSettings())},
                           {"reflective_pixels", reflective},
                           {"ssr_fallback_fraction", reflective ? double(missed) / double(reflective) : 0.0},
                           {"frames_averaged", stochastic ? kStochasticFrames : 1},
                           {"steps_per_ray", stepsPerRay(r, camera)}});
        report.entries.push_back(std::move(e));
        ++done;
    }

    // The mean depth fetches per traced ray (ssr.hits), the settings left as they were.
    double stepsPerRay(render::Renderer& r, const Camera& camera) {
        post::SsrSettings& ssr = r.postSettings().get<post::SsrSettings>();
        ssr.statistics = true;
        Image hits = renderTwice(r, camera, "ssr.hits").resource;
        ssr.statistics = false;
        double steps = 0;
        size_t rays = 0;
        for (size_t i = 0; i < hits.f32.size(); i += 4)
            if (hits.f32[i + 2] > 0.0f) steps += hits.f32[i + 2], ++rays;
        return rays ? steps / double(rays) : 0.0;
    }

    // The whole frame (SSR and the tone mapper) with the ray-traced reflection composited in
    // place of the trace, SSR's ground truth frame; each variant's frame and the frame without
    // SSR against it.
    void finalFramesWithReflections(const std::string& camName, const Camera& camera, const analysis::ReflectionReference& rt) {
        static constexpr const char* kTruth = "final, ray-traced reflections";
        const size_t truthIndex = report.entries.size();
        auto frame = [&](const std::string& name, const std::string& variant, const Image* given,
                         std::optional<post::SsrGlossy> glossy = std::nullopt) {
            render::Renderer& r = *rendererFor({}).second;
            r.postSettings() = baseChain;
            post::applyEffectList(r.postSettings(), variant.empty() ? "tonemap" : "ssr,tonemap");
            if (!variant.empty()) setSsr(r, variant, glossy);
            render::FrameResult f = renderTwice(r, camera, "", nullptr, given);
            analysis::StudyEntry e;
            e.camera = camName;
            e.name = name;
            e.group = given ? "ssr_final_reference" : "ssr_final_vs_ray_traced";
            e.image = f.ldr;
            e.gpuMs = f.gpuMs;
            for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
            if (!given) {
                e.reference = kTruth;
                compare(e, report.entries.at(truthIndex), o.pixelsPerDegree, o.width, o.height);
            }
            e.settings = {{"post", post::writeChainSettings(r.postSettings())}};
            if (given)
                e.settings["method"] =
                    "the renderer's frame with the Embree reflection (above) composited by SSR's brdf composite in place "
                    "of its trace";
            report.entries.push_back(std::move(e));
            ++done;
        };
        progress(done, total, camName + " frame with ray-traced reflections");
        frame(kTruth, "dda", &rt.reflection);
        for (const std::string& variant : post::findEffect("ssr")->variants()) {
            progress(done, total, camName + " frame with ssr " + variant);
            frame(fmt::format("final, ssr={}", variant), variant, nullptr);
        }
        progress(done, total, camName + " frame with ssr hiz stochastic");
        frame("final, ssr=hiz stochastic", "hiz", nullptr, post::SsrGlossy::stochastic);
        progress(done, total, camName + " frame without ssr");
        frame("final, no ssr", "", nullptr);
    }

    // ---- Ambient occlusion: each AO variant's visibility against ray-traced AO (Embree, the
    // scene's radius), and the final frame lit with each against the frame lit with ray-traced AO.
    static constexpr const char* kAoTruth = "ao, ray traced";
    static constexpr const char* kAoFinalTruth = "final, ray-traced ao";
    // The reference's own noise at 256 cosine-weighted rays is at most 0.5/√256 ≈ 0.03 per pixel
    // (at v = 0.5), under the variants' errors; it costs 0.4-0.9 s at 320×180 on two cores.
    static constexpr int kAoRays = 256;

    // Steps of ambientOcclusionFrom: the trace, each variant's visibility at full and half
    // resolution, the ray-traced final frame, each variant's final frame, and the one without AO.
    static size_t ambientOcclusionSteps() { return 3 + 4 * post::findEffect("ao")->variants().size(); }

    void ambientOcclusionFrom(const std::string& camName, const Camera& camera) {
        analysis::AmbientOcclusionReference rt = traceAo(camName, camera);
        const Image truth = report.entries.back().image;  // a copy: entries grow below
        for (const std::string& variant : post::findEffect("ao")->variants())
            for (bool half : {false, true}) aoVisibility(camName, camera, rt, truth, variant, half);
        aoFinals(camName, camera, rt);
    }

    analysis::AmbientOcclusionReference traceAo(const std::string& camName, const Camera& camera) {
        progress(done, total, camName + " ray-traced ao");
        const float radius = baseChain.get<post::AoSettings>().radius;
        auto start = std::chrono::steady_clock::now();
        analysis::AmbientOcclusionReference rt = analysis::traceAmbientOcclusion(base, camera, o.width, o.height, radius, kAoRays);
        double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        analysis::StudyEntry truth;
        truth.camera = camName;
        truth.name = kAoTruth;
        truth.group = "ao_reference";
        truth.image = greyImage(rt.visibility, o.width, o.height);
        truth.settings = {{"method",
                           "Embree 3 ray tracing on the CPU: the cosine-weighted fraction of the hemisphere about each pixel's "
                           "surface normal whose rays travel the radius unoccluded (hard cutoff)"},
                          {"radius", radius},
                          {"rays_per_pixel", kAoRays},
                          {"covered_pixels", coveredPixels(rt)},
                          {"encoding", "visibility v as grey v*255, no transfer curve (as the GPU debug view shows ao.visibility)"},
                          {"cpu_ms", ms}};
        report.entries.push_back(std::move(truth));
        ++done;
        return rt;
    }

    // The AO part renders at the traced pixels: the output size, without SSAA or a resolution
    // scale, which would put the visibility at another size than the ray tracer's.
    std::vector<std::string> aoRenderOverrides() const {
        std::vector<std::string> ov;
        if (base.render.ssaa()) ov.push_back("render.aa=none");
        if (base.render.resolutionScale != 1.0f) ov.push_back("render.resolution_scale=1");
        return ov;
    }

    // The base chain with AO on as `variant`. `alone`: only AO runs (nothing else changes the
    // visibility, and no TAA jitter moves it off the traced pixel centres), with intensity and
    // power 1, since the reference is the bare visibility.
    post::ChainSettings aoChain(const std::string& variant, bool half, bool alone) const {
        post::ChainSettings s = baseChain;
        if (alone) post::applyEffectList(s, "ao");
        s.setEnabled("ao", true);
        post::AoSettings& ao = s.get<post::AoSettings>();
        parseChoice(variant, ao.variant);
        ao.halfResolution = half;
        if (alone) ao.intensity = ao.power = 1.0f;
        return s;
    }

    void aoVisibility(const std::string& camName, const Camera& camera, const analysis::AmbientOcclusionReference& rt, const Image& truth,
                      const std::string& variant, bool half) {
        std::string label = aoLabel(variant, half);
        progress(done, total, camName + " " + label + " vs ray traced");
        render::Renderer& r = *rendererFor(aoRenderOverrides()).second;
        r.postSettings() = aoChain(variant, half, true);
        render::FrameResult f = renderTwice(r, camera, "ao.visibility");
        std::vector<float> v = channel(f.resource, 0);
        analysis::StudyEntry e = frameEntry(camName, label + " visibility", "ao_vs_ray_traced", kAoTruth, f, r);
        e.image = greyImage(v, o.width, o.height);
        // PSNR and FLIP over the pixels with a surface only (the sky has no occlusion to get right).
        e.psnr = analysis::psnrMasked(e.image, truth, rt.coverage);
        e.ssim = analysis::ssim(e.image, truth);
        analysis::FlipResult fl = analysis::flip(truth, e.image, o.pixelsPerDegree);
        e.flip = analysis::maskedMean(fl.map, rt.coverage);
        e.flipMap = analysis::colourMap(fl.map, o.width, o.height);
        e.diffMap = analysis::differenceHeatmap(e.image, truth);
        std::vector<float> diff(v.size()), absDiff(v.size());
        for (size_t i = 0; i < v.size(); ++i) {
            diff[i] = v[i] - rt.visibility[i];
            absDiff[i] = std::abs(diff[i]);
        }
        e.settings["variant"] = variant;
        e.settings["half_resolution"] = half;
        e.settings["bias"] = analysis::maskedMean(diff, rt.coverage);  // < 0: darker than the truth
        e.settings["mae"] = analysis::maskedMean(absDiff, rt.coverage);
        e.settings["ao_ms"] = aoMs(f);
        report.entries.push_back(std::move(e));
        ++done;
    }

    // The final frame lit with the ray-traced AO, then with each variant and with none, each
    // against it: what each variant's error does to the image, and what AO adds at all.
    void aoFinals(const std::string& camName, const Camera& camera, const analysis::AmbientOcclusionReference& rt) {
        progress(done, total, camName + " " + kAoFinalTruth);
        render::Renderer& r = *rendererFor(aoRenderOverrides()).second;
        r.postSettings() = baseChain;
        r.postSettings().setEnabled("ao", false);
        const post::AoSettings& ao = baseChain.get<post::AoSettings>();
        Image given = app::litVisibility(rt, ao);
        render::FrameResult f = renderTwice(r, camera, "", &given);
        size_t ref = report.entries.size();
        report.entries.push_back(frameEntry(camName, kAoFinalTruth, "ao_final_reference", "", f, r));
        report.entries.back().settings["ambient_occlusion"] =
            "ray traced (ao, ray traced), shaped by the scene's intensity, power and specular occlusion";
        ++done;
        for (const std::string& variant : post::findEffect("ao")->variants())
            for (bool half : {false, true})
                aoFinal(camName, camera, "final, " + aoLabel(variant, half), aoChain(variant, half, false), ref);
        post::ChainSettings off = baseChain;
        off.setEnabled("ao", false);
        aoFinal(camName, camera, "final, ao off", off, ref);
    }

    void aoFinal(const std::string& camName, const Camera& camera, const std::string& name, const post::ChainSettings& chain, size_t ref) {
        progress(done, total, camName + " " + name);
        render::Renderer& r = *rendererFor(aoRenderOverrides()).second;
        r.postSettings() = chain;
        render::FrameResult f = renderTwice(r, camera);
        analysis::StudyEntry e = frameEntry(camName, name, "ao_final", kAoFinalTruth, f, r);
        compare(e, report.entries.at(ref), o.pixelsPerDegree, o.width, o.height);
        e.settings["ao_ms"] = aoMs(f);
        report.entries.push_back(std::move(e));
        ++done;
    }

    // An entry of a rendered frame: its display image, time and passes, and the chain it ran.
    static analysis::StudyEntry frameEntry(const std::string& camName, const std::string& name, const std::string& group,
                                           const std::string& reference, render::FrameResult& f, const render::Renderer& r) {
        analysis::StudyEntry e;
        e.camera = camName;
        e.name = name;
        e.group = group;
        e.reference = reference;
        e.image = std::move(f.ldr);
        e.gpuMs = f.gpuMs;
        for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
        e.settings = {{"post", post::writeChainSettings(r.postSettings())}};
        return e;
    }

    // Every anti-aliasing method along an orbit of the scene's camera (app/temporal_study.h).
    void temporal(const std::string& camera) {
        TemporalOptions t;
        t.scene = scenePath;
        t.camera = camera;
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

    // Depth of field and motion blur against accumulation references (app/lens_study.h).
    void lens(const std::string& camera) {
        LensOptions l;
        l.scene = scenePath;
        l.camera = camera;
        l.overrides = o.overrides;
        l.width = o.width;
        l.height = o.height;
        l.samples = o.lensSamples;
        l.pixelsPerDegree = o.pixelsPerDegree;
        l.serialTiming = serial;
        for (analysis::StudyEntry& e : lensStudy(ctx, compiler, l, [&](const std::string& what) {
                 progress(done, total, what);
                 ++done;
             }))
            report.entries.push_back(std::move(e));
    }
};

// ---- the work list (app/study_shard.h): scenes × camera views × parts

struct LoadedScene {
    std::string file;
    Scene scene;
    post::ChainSettings chain;
};

// One view of a scene: one of its cameras, or the k-th orbit about that camera's target.
struct View {
    std::string name, sceneCamera;
    Camera camera;
};

struct WorkItem {
    size_t scene;      // in the loaded scenes
    std::string part;  // effects, reflections, ao (each view); lens, temporal (each scene camera)
    View view;
    std::string id;
};

// The cameras the study runs: --camera's, or every camera of the scene.
std::vector<NamedCamera> studiedCameras(const Scene& s, const std::string& which) {
    if (which.empty()) return s.cameras;
    for (const NamedCamera& c : s.cameras)
        if (c.name == which) return {c};
    for (size_t i = 0; i < s.cameras.size(); ++i)
        if (std::to_string(i) == which) return {s.cameras[i]};
    return {{which, s.camera}};  // loadScene has checked the name
}

std::vector<View> views(const Scene& s, const Options& o) {
    std::vector<View> out;
    const bool legacy = s.cameras.size() == 1 && s.cameras.front().name == "cam0";  // orbits named cam1, cam2 … as before
    for (const NamedCamera& c : studiedCameras(s, o.camera))
        for (int k = 0; k < o.cameras; ++k)
            out.push_back({k == 0   ? c.name
                           : legacy ? fmt::format("cam{}", k)
                                    : fmt::format("{}+{}", c.name, k),
                           c.name, orbit(c.camera, k)});
    return out;
}

bool wants(const Options& o, const char* p) { return o.parts.empty() || std::find(o.parts.begin(), o.parts.end(), p) != o.parts.end(); }

std::vector<WorkItem> workList(const std::vector<LoadedScene>& scenes, const Options& o) {
    std::vector<WorkItem> items;
    const bool lens = wants(o, "lens") && o.lensSamples > 0, temporal = wants(o, "temporal") && o.temporalFrames > 0;
    for (size_t s = 0; s < scenes.size(); ++s) {
        for (const View& v : views(scenes[s].scene, o))
            for (const char* part : {"effects", "reflections", "ao"})
                if (wants(o, part)) items.push_back({s, part, v, fmt::format("{}|{}|{}", scenes[s].file, v.name, part)});
        for (const NamedCamera& c : studiedCameras(scenes[s].scene, o.camera))
            for (const char* part : {"lens", "temporal"})
                if (std::string(part) == "lens" ? lens : temporal)
                    items.push_back({s, part, {c.name, c.name, c.camera}, fmt::format("{}|{}|{}", scenes[s].file, c.name, part)});
    }
    return items;
}

// Every scene loaded and its chain validated before the GPU starts; with --keep-going, one that
// fails is skipped and named in the report.
std::vector<LoadedScene> loadScenes(const Options& o, std::vector<std::pair<std::string, std::string>>& skipped) {
    std::vector<LoadedScene> out;
    for (const std::string& file : o.scenes) try {
            Scene s = loadScene(file, o.overrides, o.camera);
            post::ChainSettings chain = post::readChainSettings(s.post, file);
            out.push_back({file, std::move(s), std::move(chain)});
        } catch (const Error& e) {
            if (!o.keepGoing) throw;
            std::fprintf(stderr, "warning: skipping %s (--keep-going)\n", e.what());
            skipped.push_back({file, e.what()});
        }
    return out;
}

// What makes two runs one study (app/study_shard.h): merge compares it between shards.
Json studyHeader(const Options& o, const gpu::Context& ctx, bool serial, const std::vector<std::pair<std::string, std::string>>& skipped,
                 const std::vector<WorkItem>& work) {
    Json scenes = Json::array(), skippedJson = Json::array(), ids = Json::array();
    for (const std::string& f : o.scenes) scenes.push_back({{"file", f}, {"hash", std::filesystem::exists(f) ? sceneHash(f) : "missing"}});
    for (const auto& [file, error] : skipped) skippedJson.push_back({{"file", file}, {"error", error}});
    for (const WorkItem& w : work) ids.push_back(w.id);
    std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    Json settings = {{"camera", o.camera},
                     {"orbits", o.cameras},
                     {"width", o.width},
                     {"height", o.height},
                     {"temporal_frames", o.temporalFrames},
                     {"temporal_degrees", o.temporalDegreesPerFrame},
                     {"lens_samples", o.lensSamples},
                     {"parts", o.parts},
                     {"ppd", o.pixelsPerDegree},
                     {"overrides", o.overrides},
                     {"keep_going", o.keepGoing}};
    return {{"commit", AFTERGLOW_COMMIT},
            {"settings", settings},
            {"scenes", scenes},
            {"scene_list", fmt::format("{}", fmt::join(o.scenes, ", "))},
            {"skipped", skippedJson},
            {"work", ids},
            {"device", ctx.info().name},
            {"driver", ctx.info().driver},
            {"timing", serial ? "serial wall time per pass (CPU device)" : "GPU timestamps"},
            {"command", o.commandLine},
            {"date", date},
            {"width", o.width},
            {"height", o.height},
            {"flip_pixels_per_degree", o.pixelsPerDegree}};
}

size_t steps(const WorkItem& w, size_t configs, const gpu::Context& ctx) {
    if (w.part == "effects") return configs;
    if (w.part == "reflections") return StudyRun::reflectionSteps();
    if (w.part == "ao") return StudyRun::ambientOcclusionSteps();
    return w.part == "lens" ? lensSteps() : temporalSteps(ctx);
}

// One item on `run`, from fresh renderers: what an item measures never depends on what ran
// before it in the same process (TAA's history, auto exposure's state), so a shard's items equal
// the unsharded run's. The loaded scenes are kept: rendering does not change them.
ItemResult runItem(StudyRun& run, const WorkItem& w, const std::vector<Config>& configs) {
    run.report = {};
    for (auto& [key, slot] : run.renderers) slot.second.reset();
    if (w.part == "effects") {
        std::map<std::string, size_t> index;
        run.configurationsFrom(w.view.name, w.view.camera, configs, index);
    } else if (w.part == "reflections") {
        run.reflectionsFrom(w.view.name, w.view.camera);
    } else if (w.part == "ao") {
        run.ambientOcclusionFrom(w.view.name, w.view.camera);
    } else if (w.part == "lens") {
        run.lens(w.view.sceneCamera);
    } else {
        run.temporal(w.view.sceneCamera);
    }
    ItemResult r{w.id,
                 std::move(run.report.entries),
                 std::move(run.report.temporal),
                 run.report.temporalFrames,
                 run.report.temporalMeasured,
                 run.report.temporalPath};
    for (analysis::StudyEntry& e : r.entries) {
        e.scene = run.scenePath;
        if (w.part == "lens") e.camera = w.view.name;  // lensStudy names its one camera cam0
    }
    for (analysis::TemporalRow& t : r.temporal) {
        t.scene = run.scenePath;
        t.camera = w.view.name;
    }
    return r;
}

void writeReport(const analysis::StudyReport& report, const std::string& output, bool html) {
    std::filesystem::path dir(output);
    writeFileAtomic(dir / "results.json", analysis::toJson(report).dump(2) + "\n");
    writeFileAtomic(dir / "results.csv", analysis::toCsv(report));
    if (html) writeFileAtomic(dir / "index.html", analysis::toHtml(report));
    std::printf("wrote %s/%sresults.json, results.csv (%zu configurations)\n", output.c_str(), html ? "index.html, " : "",
                report.entries.size());
}

void checkOptions(const Options& o) {
    if (o.scenes.empty()) throw Error("study", "no scene given (study SCENE… or study merge DIR… -o OUT)");
    if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
        throw Error("study", fmt::format("size {}x{} out of range (16..8192)", o.width, o.height));
    if (o.cameras < 1 || o.cameras > 16) throw Error("--cameras", "1..16");
    if (o.temporalFrames == 1)
        throw Error("--temporal-frames", "1: flicker compares a frame with the one before it (0 skips the part, else 2..240)");
}

}  // namespace

int run(const Options& o) {
    checkOptions(o);
    const Shard shard = o.shard.empty() ? Shard{} : parseShard(o.shard);
    std::vector<std::pair<std::string, std::string>> skipped;
    std::vector<LoadedScene> scenes = loadScenes(o, skipped);  // validates everything before the GPU starts
    if (scenes.empty()) throw Error("study", "every scene failed to load");
    const std::vector<WorkItem> work = workList(scenes, o);
    app::GpuSession gpu(o.gpu);
    const bool serial = gpu.ctx.info().type == "cpu";
    const std::vector<Config> configs = wants(o, "effects") ? configurations(gpu.ctx) : std::vector<Config>{};
    size_t total = 0;
    for (size_t k = 0; k < work.size(); ++k)
        if (shard.takes(k)) total += steps(work[k], configs.size(), gpu.ctx);
    std::vector<ItemResult> results;
    size_t done = 0;
    for (size_t s = 0; s < scenes.size(); ++s) {
        StudyRun run{o, scenes[s].file, scenes[s].scene, gpu.ctx, gpu.compiler, serial, scenes[s].chain, {}};
        run.done = done;
        run.total = total;
        for (size_t k = 0; k < work.size(); ++k)
            if (work[k].scene == s && shard.takes(k)) results.push_back(runItem(run, work[k], configs));
        done = run.done;
    }
    progress(total, total, "writing");
    gpu.checkValidation();
    const Json header = studyHeader(o, gpu.ctx, serial, skipped, work);
    if (!o.shard.empty()) {
        writePartial({o.output, header, shard, results});
        std::printf("wrote shard %d/%d to %s (%zu of %zu work items)\n", shard.index, shard.count, o.output.c_str(), results.size(),
                    work.size());
        return 0;
    }
    std::vector<const ItemResult*> ordered;
    for (const ItemResult& r : results) ordered.push_back(&r);
    writeReport(assemble(header, ordered), o.output, o.html);
    return 0;
}

int runMerge(const std::vector<std::string>& dirs, const std::string& output, bool html) {
    std::vector<Partial> shards;
    for (const std::string& d : dirs) shards.push_back(readPartial(d, html));
    writeReport(merge(shards), output, html);
    return 0;
}

}  // namespace afterglow::study
