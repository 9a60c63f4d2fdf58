#include "app/temporal_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/metrics.h"
#include "asset/camera_orbit.h"
#include "post/chain.h"
#include "render/renderer.h"

namespace afterglow::study {

namespace {

struct Method {
    std::string name;
    std::string effects;                 // the post effects that run (--effects): the tone mapper and the method's
    std::vector<std::string> overrides;  // as --set takes them
};

std::vector<Method> methods(const gpu::Context& ctx) {
    std::vector<Method> m{{"none", "tonemap", {"render.aa=none"}}};
    for (const post::Effect& e : post::effects()) {
        if (!e.antiAliasing) continue;
        std::vector<std::string> variants = e.variants();
        if (variants.empty()) m.push_back({e.name, "tonemap," + e.name, {"render.aa=none"}});
        for (const std::string& v : variants)
            m.push_back({e.name + "=" + v, "tonemap," + e.name, {"render.aa=none", fmt::format("{}.{}={}", e.name, e.variantKey, v)}});
    }
    for (const char* scale : {"0.75", "0.5"})
        m.push_back(
            {fmt::format("taa, scale {}", scale), "tonemap,taa", {"render.aa=none", std::string("render.resolution_scale=") + scale}});
    const VkPhysicalDeviceLimits& lim = ctx.properties().limits;
    if (lim.framebufferColorSampleCounts & lim.framebufferDepthSampleCounts & VK_SAMPLE_COUNT_4_BIT)
        m.push_back({"msaa 4x", "tonemap", {"render.aa=msaa", "render.msaa_samples=4"}});
    m.push_back({"ssaa 2x2", "tonemap", {"render.aa=ssaa", "render.ssaa_factor=2"}});
    return m;
}

// The orbit's camera at `frame`: the scene's, turned about its target's vertical axis.
Camera cameraAt(const Camera& c, int frame, float degreesPerFrame) { return orbitedCamera(c, degreesPerFrame * float(frame)); }

// One scene and its renderer, stepped along the path frame by frame (history carried).
struct Sequence {
    Scene scene;
    render::Renderer renderer;
    Camera start;
    Sequence(gpu::Context& ctx, gpu::ShaderCompiler& sc, const TemporalOptions& o, std::vector<std::string> ov, const std::string& effects)
        : scene(loadScene(o.scene, ov, o.camera)), renderer(ctx, sc, scene), start(scene.camera) {
        post::applyEffectList(renderer.postSettings(), effects);
    }
    render::FrameResult frame(const TemporalOptions& o, int t, const std::string& readResource = "") {
        animateScene(scene, float(t) / o.fps);
        render::FrameRequest req;
        req.width = uint32_t(o.width);
        req.height = uint32_t(o.height);
        req.camera = cameraAt(start, t, o.degreesPerFrame);
        req.serialTiming = o.serialTiming;
        req.frameTime = 1.0f / o.fps;
        req.readResource = readResource;
        return renderer.render(req);
    }
};

// Pixels whose surface the previous frame did not show: their motion leads off screen, or the
// previous frame's pixel there moved otherwise (another surface) by more than half a pixel.
std::vector<float> disoccluded(const Image& velocity, const Image& previousVelocity) {
    const int w = velocity.width, h = velocity.height;
    std::vector<float> mask(size_t(w) * h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float* v = &velocity.f32[(size_t(y) * w + x) * 4];
            float px = (float(x) + 0.5f) - v[0] * float(w), py = (float(y) + 0.5f) - v[1] * float(h);
            bool off = px < 0 || py < 0 || px >= float(w) || py >= float(h);
            float moved = 1e9f;
            if (!off) {
                const float* pv = &previousVelocity.f32[(size_t(py) * w + size_t(px)) * 4];
                moved = std::hypot((pv[0] - v[0]) * float(w), (pv[1] - v[1]) * float(h));
            }
            mask[size_t(y) * w + x] = off || moved > 0.5f ? 1.0f : 0.0f;
        }
    return mask;
}

double meanAbs(const Image& a, const Image& b, const std::vector<float>* mask = nullptr) {
    double sum = 0.0, n = 0.0;
    for (size_t px = 0; px < size_t(a.width) * a.height; ++px) {
        float m = mask ? (*mask)[px] : 1.0f;
        if (m <= 0.0f) continue;
        for (size_t c = 0; c < 3; ++c) sum += m * std::abs(int(a.u8[px * 4 + c]) - int(b.u8[px * 4 + c]));
        n += 3.0 * m;
    }
    return n > 0 ? sum / n : 0.0;
}

double luma(const Image& img, size_t px) { return 0.2126 * img.u8[px * 4] + 0.7152 * img.u8[px * 4 + 1] + 0.0722 * img.u8[px * 4 + 2]; }

// How much more the method's image changed from frame to frame than the reference's, per pixel.
double flicker(const Image& now, const Image& before, const Image& refNow, const Image& refBefore) {
    double sum = 0.0;
    const size_t n = size_t(now.width) * now.height;
    for (size_t px = 0; px < n; ++px)
        sum += std::max(0.0, std::abs(luma(now, px) - luma(before, px)) - std::abs(luma(refNow, px) - luma(refBefore, px)));
    return sum / double(n);
}

struct Reference {
    std::vector<Image> frames;
    std::vector<std::vector<float>> disocclusion;  // per frame (empty at frame 0)
};

Reference reference(gpu::Context& ctx, gpu::ShaderCompiler& sc, const TemporalOptions& o) {
    std::vector<std::string> ov = o.overrides;
    ov.insert(ov.end(), {"render.aa=ssaa", "render.ssaa_factor=4"});
    Sequence seq(ctx, sc, o, ov, "tonemap");
    Reference r;
    Image previousVelocity;
    for (int t = 0; t < o.frames; ++t) {
        render::FrameResult f = seq.frame(o, t, "ssaa.velocity");
        r.frames.push_back(std::move(f.ldr));
        r.disocclusion.push_back(t > 0 ? disoccluded(f.resource, previousVelocity) : std::vector<float>{});
        previousVelocity = std::move(f.resource);
    }
    return r;
}

analysis::TemporalRow measure(gpu::Context& ctx, gpu::ShaderCompiler& sc, const TemporalOptions& o, const Method& m, const Reference& ref) {
    std::vector<std::string> ov = o.overrides;
    ov.insert(ov.end(), m.overrides.begin(), m.overrides.end());
    Sequence seq(ctx, sc, o, ov, m.effects);
    analysis::TemporalRow row;
    row.method = m.name;
    row.settings = {{"effects", m.effects}, {"set", m.overrides}};
    const int first = o.frames - temporalMeasuredFrames(o.frames);
    std::vector<double> ms;
    Image previous;
    for (int t = 0; t < o.frames; ++t) {
        render::FrameResult f = seq.frame(o, t);
        if (t >= first) {
            row.error += meanAbs(f.ldr, ref.frames[size_t(t)]);
            row.flip += analysis::flip(ref.frames[size_t(t)], f.ldr, o.pixelsPerDegree).mean;
            row.ghosting += meanAbs(f.ldr, ref.frames[size_t(t)], &ref.disocclusion[size_t(t)]);
            row.flicker += flicker(f.ldr, previous, ref.frames[size_t(t)], ref.frames[size_t(t) - 1]);
            ms.push_back(f.gpuMs);
        }
        previous = std::move(f.ldr);
    }
    const double n = double(ms.size());
    row.error /= n;
    row.flip /= n;
    row.ghosting /= n;
    row.flicker /= n;
    std::nth_element(ms.begin(), ms.begin() + long(ms.size() / 2), ms.end());
    row.gpuMs = ms[ms.size() / 2];
    return row;
}

}  // namespace

size_t temporalSteps(const gpu::Context& ctx) { return methods(ctx).size() + 1; }

int temporalMeasuredFrames(int frames) { return frames - std::min(8, frames / 2); }

std::vector<analysis::TemporalRow> temporalStudy(gpu::Context& ctx, gpu::ShaderCompiler& compiler, const TemporalOptions& o,
                                                 const std::function<void(const std::string&)>& progress) {
    progress("temporal reference (ssaa 4x4)");
    Reference ref = reference(ctx, compiler, o);
    std::vector<analysis::TemporalRow> rows;
    for (const Method& m : methods(ctx)) {
        progress("temporal " + m.name);
        rows.push_back(measure(ctx, compiler, o, m, ref));
    }
    return rows;
}

}  // namespace afterglow::study
