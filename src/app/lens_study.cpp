#include "app/lens_study.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "analysis/metrics.h"
#include "asset/camera_orbit.h"
#include "core/math.h"
#include "post/chain.h"
#include "post/dof.h"
#include "post/motion_blur.h"
#include "render/renderer.h"

namespace afterglow::study {

glm::vec2 diskSample(int i, int n) {
    constexpr float kGoldenAngle = 2.39996323f;  // π(3 − √5)
    float r = std::sqrt((float(i) + 0.5f) / float(n)), a = kGoldenAngle * float(i);
    return {r * std::cos(a), r * std::sin(a)};
}

ShearedView apertureView(const Camera& c, glm::vec2 a, float focusDistance, uint32_t w, uint32_t h) {
    glm::mat4 view = viewMatrix(c.position, c.target);
    glm::vec3 right{view[0][0], view[1][0], view[2][0]}, up{view[0][1], view[1][1], view[2][1]};
    ShearedView s;
    s.camera = c;
    s.camera.position += a.x * right + a.y * up;
    s.camera.target += a.x * right + a.y * up;
    // A point at view depth d moves by P·a·(1/d) in NDC when the camera moves by a; shifting the
    // projection by P·a/S puts it back for d = S (the focus plane), as a thin lens images it.
    glm::mat4 p = perspectiveReversedZ(glm::radians(c.fov), float(w) / float(h), c.zNear, c.zFar);
    glm::vec2 ndcShift{p[0][0] * a.x / focusDistance, p[1][1] * a.y / focusDistance};
    s.jitter = ndcShift * glm::vec2(w, h) * 0.5f;  // FrameRequest::jitter: 2 NDC units per w (h) pixels
    return s;
}

Aperture dofAperture(const Scene& scene, const post::ChainSettings& chain) {
    const post::DofSettings& d = chain.get<post::DofSettings>();
    const Lens& lens = scene.camera.lens;
    return {d.aperture > 0.0f ? lens.focalLength * 1e-3f / d.aperture : lens.apertureDiameter(),
            d.focusDistance > 0.0f ? d.focusDistance : lens.focusDistance};
}

float motionBlurShutter(const Scene& scene, const post::ChainSettings& chain) {
    return scene.camera.lens.shutter * chain.get<post::MotionBlurSettings>().shutterScale;
}

namespace {

// The chain with the effects that would blur or move the renders switched off, for one scope.
class PinholeChain {
public:
    explicit PinholeChain(render::Renderer& r) : r_(r), saved_(r.postSettings()) {
        for (const char* fx : {"dof", "motion_blur", "taa"})
            if (post::findEffect(fx)) r.postSettings().setEnabled(fx, false);
    }
    ~PinholeChain() { r_.postSettings() = saved_; }
    PinholeChain(const PinholeChain&) = delete;
    PinholeChain& operator=(const PinholeChain&) = delete;

private:
    render::Renderer& r_;
    post::ChainSettings saved_;
};

struct Accumulator {
    std::vector<double> sum;
    int count = 0;
    void add(const Image& hdr) {
        if (sum.empty()) sum.assign(hdr.f32.size(), 0.0);
        for (size_t i = 0; i < sum.size(); ++i) sum[i] += hdr.f32[i];
        ++count;
    }
    Image mean(uint32_t w, uint32_t h) const {
        Image m;
        m.width = int(w);
        m.height = int(h);
        m.type = Image::Type::F32;
        m.f32.resize(sum.size());
        for (size_t i = 0; i < sum.size(); ++i) m.f32[i] = float(sum[i] / count);
        return m;
    }
};

render::FrameRequest hdrRequest(uint32_t w, uint32_t h) {
    render::FrameRequest req;
    req.width = w;
    req.height = h;
    req.readLdr = false;
    req.readHdr = true;
    return req;
}

}  // namespace

Image accumulateDepthOfField(render::Renderer& r, const Camera& c, float apertureDiameter, float focusDistance, uint32_t w, uint32_t h,
                             int n) {
    PinholeChain pinhole(r);
    Accumulator acc;
    render::FrameRequest req = hdrRequest(w, h);
    for (int i = 0; i < n; ++i) {
        ShearedView v = apertureView(c, diskSample(i, n) * (0.5f * apertureDiameter), focusDistance, w, h);
        req.camera = v.camera;
        req.jitter = v.jitter;
        acc.add(r.render(req).hdr);
    }
    return acc.mean(w, h);
}

Image accumulateMotionBlur(render::Renderer& r, Scene& scene, const std::function<Camera(float)>& cameraAt, float time, float shutter,
                           uint32_t w, uint32_t h, int n) {
    PinholeChain pinhole(r);
    Accumulator acc;
    render::FrameRequest req = hdrRequest(w, h);
    for (int i = 0; i < n; ++i) {
        float t = time + shutter * ((float(i) + 0.5f) / float(n) - 0.5f);
        animateScene(scene, t);
        req.camera = cameraAt(t);
        acc.add(r.render(req).hdr);
    }
    return acc.mean(w, h);
}

namespace {

using analysis::StudyEntry;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The GPU time of the passes an effect adds ("<name>.*").
double effectMs(const render::FrameResult& f, const std::string& name) {
    double ms = 0;
    for (const auto& t : f.timings)
        if (t.name.rfind(name + ".", 0) == 0) ms += t.ms;
    return ms;
}

struct LensRun {
    const LensOptions& o;
    Scene scene;
    render::Renderer renderer;
    post::ChainSettings chain;  // the scene's
    const std::function<void(const std::string&)>& progress;
    std::vector<StudyEntry> entries;
    uint32_t w, h;

    LensRun(gpu::Context& ctx, gpu::ShaderCompiler& sc, const LensOptions& opt, const std::vector<std::string>& overrides,
            const std::function<void(const std::string&)>& report)
        : o(opt),
          scene(loadScene(opt.scene, overrides, opt.camera)),
          renderer(ctx, sc, scene),
          chain(post::readChainSettings(scene.post, opt.scene)),
          progress(report),
          w(uint32_t(opt.width)),
          h(uint32_t(opt.height)) {}

    StudyEntry entry(const std::string& name, const std::string& group, const std::string& reference, const Image& hdr) const {
        StudyEntry e;
        e.camera = "cam0";
        e.name = name;
        e.group = group;
        e.reference = reference;
        e.image = analysis::displayEncode(hdr);
        return e;
    }

    // `e` against the reference entry `ref`; `mask` (optional) splits FLIP into where it is 1 and 0.
    void compare(StudyEntry& e, const StudyEntry& ref, const std::vector<float>* inFocus = nullptr) const {
        e.psnr = analysis::psnr(e.image, ref.image);
        e.ssim = analysis::ssim(e.image, ref.image);
        analysis::FlipResult fl = analysis::flip(ref.image, e.image, o.pixelsPerDegree);
        e.flip = fl.mean;
        e.flipMap = analysis::colourMap(fl.map, int(w), int(h));
        e.diffMap = analysis::differenceHeatmap(e.image, ref.image);
        if (!inFocus) return;
        std::vector<float> outOfFocus(inFocus->size());
        for (size_t i = 0; i < outOfFocus.size(); ++i) outOfFocus[i] = 1.0f - (*inFocus)[i];
        e.settings["flip_in_focus"] = analysis::maskedMean(fl.map, *inFocus);
        e.settings["flip_out_of_focus"] = analysis::maskedMean(fl.map, outOfFocus);
    }

    // Variant `v` of effect `fx` against the truth: its image, time and passes, the chain it ran.
    StudyEntry variantEntry(const std::string& fx, const std::string& v, const StudyEntry& truth, const render::FrameResult& f,
                            const std::vector<float>* inFocus = nullptr) const {
        StudyEntry e = entry(fx + "=" + v, fx + "_vs_accumulated", truth.name, f.hdr);
        compare(e, truth, inFocus);
        e.gpuMs = f.gpuMs;
        for (auto& t : f.timings) e.passes.push_back({t.name, t.ms});
        e.settings["variant"] = v;
        e.settings["effect_ms"] = effectMs(f, fx);
        e.settings["post"] = post::writeChainSettings(renderer.postSettings());
        return e;
    }

    // Renders twice (pipelines, then the measured frame) with `fx` alone as variant `v` ("" for none).
    // `tweak` adjusts the effect's settings after the variant is chosen.
    render::FrameResult renderAlone(const std::string& fx, const std::string& v, render::FrameRequest req,
                                    const std::function<void(post::ChainSettings&)>& tweak = {}) {
        post::ChainSettings s = chain;
        post::applyEffectList(s, v.empty() ? "none" : fx);
        if (!v.empty()) post::selectVariant(*post::findEffect(fx), s.at(fx), v);
        if (fx == "dof") s.get<post::DofSettings>().autofocus = false;  // the reference focuses at the distance
        if (tweak) tweak(s);
        renderer.postSettings() = s;
        req.serialTiming = o.serialTiming;
        renderer.render(req);
        return renderer.render(req);
    }

    void depthOfField();
    void motionBlur();
};

void LensRun::depthOfField() {
    const Aperture a = dofAperture(scene, chain);
    const float aperture = a.diameter, focus = a.focusDistance;
    progress("depth of field, accumulated");
    auto t0 = Clock::now();
    Image truthHdr = accumulateDepthOfField(renderer, scene.camera, aperture, focus, w, h, o.samples);
    StudyEntry truth = entry(fmt::format("dof, accumulated ({} renders)", o.samples), "dof_reference", "", truthHdr);
    truth.settings = {{"method",
                       "the mean in HDR of renders with the camera over the aperture disk (Vogel's spiral), each view sheared "
                       "to keep the focus plane: the thin lens, exactly"},
                      {"renders", o.samples},
                      {"aperture_m", aperture},
                      {"focus_distance_m", focus},
                      {"wall_ms", msSince(t0)}};
    entries.push_back(truth);
    std::vector<float> inFocus;
    render::FrameRequest req = hdrRequest(w, h);
    req.readResource = "dof.coc";
    for (const std::string& v : post::findEffect("dof")->variants()) {
        progress("dof=" + v + " vs accumulated");
        render::FrameResult f = renderAlone("dof", v, req);
        inFocus.assign(size_t(w) * h, 0.0f);
        for (size_t i = 0; i < inFocus.size(); ++i) inFocus[i] = std::abs(f.resource.f32[i * 4]) < 1.0f ? 1.0f : 0.0f;
        entries.push_back(variantEntry("dof", v, truth, f, &inFocus));
    }
    // The gather without its half-resolution shortcut.
    progress("dof=gather at full resolution vs accumulated");
    render::FrameResult full =
        renderAlone("dof", "gather", req, [](post::ChainSettings& s) { s.get<post::DofSettings>().halfResolution = false; });
    entries.push_back(variantEntry("dof", "gather", truth, full, &inFocus));
    entries.back().name = "dof=gather, full resolution";
    entries.back().settings["half_resolution"] = false;
    progress("dof off vs accumulated");
    render::FrameResult pinhole = renderAlone("dof", "", hdrRequest(w, h));
    StudyEntry off = entry("dof off (pinhole)", "dof_vs_accumulated", truth.name, pinhole.hdr);
    compare(off, truth, &inFocus);
    off.gpuMs = pinhole.gpuMs;
    entries.push_back(std::move(off));
}

void LensRun::motionBlur() {
    const float dt = 1.0f / o.fps;
    const float shutter = motionBlurShutter(scene, chain);
    const Camera start = scene.camera;
    auto cameraAt = [&](float t) { return orbitedCamera(start, o.degreesPerFrame * o.fps * t); };
    progress("motion blur, accumulated");
    auto t0 = Clock::now();
    Image truthHdr = accumulateMotionBlur(renderer, scene, cameraAt, dt, shutter, w, h, o.samples);
    StudyEntry truth = entry(fmt::format("motion blur, accumulated ({} renders)", o.samples), "motion_blur_reference", "", truthHdr);
    truth.settings = {{"method", fmt::format("the mean in HDR of renders at times spread over the shutter ({:.4g} s) centred on the frame, "
                                             "the camera orbiting its target at {}° a frame, {} frames a second",
                                             shutter, o.degreesPerFrame, o.fps)},
                      {"renders", o.samples},
                      {"wall_ms", msSince(t0)}};
    entries.push_back(truth);
    // Each variant sees the frame before (at 0) and blurs the frame at dt by the motion between.
    auto frameAtDt = [&](const std::string& v) {
        render::FrameRequest req = hdrRequest(w, h);
        req.frameTime = dt;
        req.serialTiming = o.serialTiming;
        post::ChainSettings s = chain;
        post::applyEffectList(s, v.empty() ? "none" : "motion_blur");
        if (!v.empty()) post::selectVariant(*post::findEffect("motion_blur"), s.at("motion_blur"), v);
        renderer.postSettings() = s;
        for (float t : {0.0f, dt}) {
            animateScene(scene, t);
            req.camera = cameraAt(t);
            if (t > 0.0f) return renderer.render(req);
            renderer.render(req);
        }
        return render::FrameResult{};
    };
    for (const std::string& v : post::findEffect("motion_blur")->variants()) {
        progress("motion_blur=" + v + " vs accumulated");
        render::FrameResult f = frameAtDt(v);
        entries.push_back(variantEntry("motion_blur", v, truth, f));
    }
    progress("motion blur off vs accumulated");
    render::FrameResult still = frameAtDt("");
    StudyEntry off = entry("motion blur off", "motion_blur_vs_accumulated", truth.name, still.hdr);
    compare(off, truth);
    off.gpuMs = still.gpuMs;
    entries.push_back(std::move(off));
}

}  // namespace

size_t lensSteps() {
    size_t n = 3 + post::findEffect("dof")->variants().size();
    n += 2 + post::findEffect("motion_blur")->variants().size();
    return n;
}

std::vector<StudyEntry> lensStudy(gpu::Context& ctx, gpu::ShaderCompiler& compiler, const LensOptions& o,
                                  const std::function<void(const std::string&)>& progress) {
    std::vector<std::string> ov = o.overrides;
    ov.push_back("render.resolution_scale=1");  // the shear is in pixels of the output
    LensRun run(ctx, compiler, o, ov, progress);
    run.depthOfField();
    run.motionBlur();
    return std::move(run.entries);
}

}  // namespace afterglow::study
