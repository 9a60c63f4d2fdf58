#include <fmt/format.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>

#include "analysis/metrics.h"
#include "app/ao_reference.h"
#include "app/commands.h"
#include "app/gpu_session.h"
#include "app/lens_study.h"
#include "app/study_shard.h"
#include "asset/camera_path.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "gpu/shader.h"
#include "post/dof.h"
#include "render/renderer.h"

namespace afterglow {

static gpu::ContextOptions contextOptions(const RenderOptions& o) {
    gpu::ContextOptions c = o.gpu;
    c.maxDeviceMemory = o.maxGpuMemoryMiB << 20;
    return c;
}

static void requireFfmpeg(const std::string& video) {
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) throw Error(video, "ffmpeg not found (Debian: apt-get install ffmpeg)");
}

static void encodeVideo(const RenderOptions& o, float fps) {
    namespace fs = std::filesystem;
    requireFfmpeg(o.video);
    fs::path target = checkOutputPath(o.video);
    fs::path tmp = target;
    tmp += ".tmp.mp4";
    std::string cmd = fmt::format("ffmpeg -loglevel error -y -framerate {} -i '{}/frame_%05d.png' -c:v libx264 -pix_fmt yuv420p '{}'", fps,
                                  o.framesDir, tmp.string());
    if (std::system(cmd.c_str()) != 0) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(o.video, "ffmpeg failed to encode the frames");
    }
    fs::rename(tmp, target);
}

// A shard of a sequence renders this many frames before its range without writing them, so that
// what carries from frame to frame (TAA's history, motion blur's previous camera, auto exposure)
// has settled as in an unsharded render; history older than that is not reproduced.
constexpr int kShardWarmupFrames = 8;

// The frames of a camera path (its times and rate) or of --frames at --fps, each at its scene
// time, to --frames-dir and, with --video, to an MP4. With --shard i/N only the i-th of N
// contiguous ranges of frames is written (each frame keeps its number in the whole sequence).
static int renderSequence(const RenderOptions& o, Scene& scene, render::Renderer& renderer, const app::GpuSession& gpu) {
    std::optional<CameraPath> path;
    if (!o.cameraPath.empty()) path = loadCameraPath(o.cameraPath);
    namespace fs = std::filesystem;
    fs::create_directories(o.framesDir);
    const float fps = path ? path->fps : o.fps;
    const int frames = path ? std::max(1, int(std::floor(path->duration() * path->fps)) + 1) : o.frames;
    render::FrameRequest req;
    req.width = uint32_t(o.width);
    req.height = uint32_t(o.height);
    req.frameTime = 1.0f / fps;
    const study::Shard shard = o.shard.empty() ? study::Shard{} : study::parseShard(o.shard);
    const int begin = int(int64_t(frames) * shard.index / shard.count), end = int(int64_t(frames) * (shard.index + 1) / shard.count);
    for (int i = std::max(0, begin - kShardWarmupFrames); i < end; ++i) {
        if (path) {
            req.camera = path->at(float(i) / fps);
            req.camera->lens = scene.camera.lens;  // a path moves the pose; the lens is the scene's
        }
        animateScene(scene, o.time + float(i) / fps);
        render::FrameResult f = renderer.render(req);
        if (i >= begin) writePng(fs::path(o.framesDir) / fmt::format("frame_{:05d}.png", i), f.ldr);
        std::fprintf(stderr, "\rframe %d/%d", i + 1, frames);
    }
    std::fprintf(stderr, "\n");
    gpu.checkValidation();
    // Written last: a shard whose note is there has written all its frames (tools/slurm/path-merge.sbatch).
    if (!o.shard.empty())
        writeFileAtomic(fs::path(o.framesDir) / fmt::format("shard_{}_of_{}.json", shard.index, shard.count),
                        Json{{"first", begin}, {"last", end - 1}, {"frames", frames}, {"fps", fps}}.dump() + "\n");
    if (!o.video.empty()) encodeVideo(o, fps);
    std::printf("rendered frames %d..%d of %d to %s%s\n", begin, end - 1, frames, o.framesDir.c_str(),
                o.video.empty() ? "" : (" and " + o.video).c_str());
    return 0;
}

namespace {

using Ms = std::chrono::duration<double, std::milli>;

// What one still render measured, for --timings and --print-timings.
struct StillRender {
    render::FrameResult result;
    double sceneLoadMs = 0, wallMsPerFrame = 0;
};

Json timingsJson(const RenderOptions& o, const Scene& scene, render::Renderer& renderer, const gpu::Context& ctx, const StillRender& r) {
    Json j;
    j["scene"] = o.scene;
    j["device"] = ctx.info().name;
    j["driver"] = ctx.info().driver;
    j["width"] = o.width;
    j["height"] = o.height;
    j["frames"] = o.frames;
    j["settings"] = {{"render", writeSettings(scene.render)}, {"post", post::writeChainSettings(renderer.postSettings())}};
    j["geometry"] = nameOf(renderer.geometry());  // render.geometry's path, `auto` resolved
    Json passes = Json::array();
    for (auto& t : r.result.timings) passes.push_back({{"name", t.name}, {"ms", t.ms}});
    j["passes"] = passes;
    j["timing"] = r.result.serialTiming ? "serial wall time per pass" : "GPU timestamps";
    j["gpu_ms"] = r.result.gpuMs;  // without the readback pass, timed apart
    j["readback_ms"] = r.result.readbackMs;
    j["wall_ms_per_frame"] = r.wallMsPerFrame;
    j["memory"] = {{"transient_bytes", r.result.transientBytes},
                   {"transient_bytes_without_aliasing", r.result.transientBytesWithoutAliasing},
                   {"persistent_bytes", r.result.persistentBytes}};
    return j;
}

void printTimings(const RenderOptions& o, const gpu::Context& ctx, const StillRender& r) {
    const render::FrameResult& f = r.result;
    std::printf("%s on %s, %dx%d (scene load %.0f ms, %d frame(s))\n", o.scene.c_str(), ctx.info().name.c_str(), o.width, o.height,
                r.sceneLoadMs, o.frames);
    for (auto& t : f.timings) std::printf("  %-24s %8.3f ms\n", t.name.c_str(), t.ms);
    std::printf("  %-24s %8.3f ms  (%s; readback apart)\n", "total", f.gpuMs,
                f.serialTiming ? "each pass submitted alone and timed on the host" : "GPU timestamps");
    std::printf("  transient memory %.1f MiB (%.1f MiB without aliasing), persistent %.1f MiB\n", f.transientBytes / 1048576.0,
                f.transientBytesWithoutAliasing / 1048576.0, f.persistentBytes / 1048576.0);
    if (!o.png.empty()) std::printf("wrote %s\n", o.png.c_str());
    if (!o.exr.empty()) std::printf("wrote %s\n", o.exr.c_str());
}

// An output's kind by the extension of its name: the writer's format, not the name, decides
// what the bytes are, so a name that says otherwise is refused before any work.
void requireExtension(const std::string& path, const char* flag, std::initializer_list<const char*> allowed) {
    const std::string ext = lowerExtension(path);
    for (const char* a : allowed)
        if (ext == a) return;
    throw Error(path, fmt::format("{} writes {} files: the name must end in {}", flag, *allowed.begin(), fmt::join(allowed, " or ")));
}

// Checks what can be checked before the GPU starts, and is run again once the scene and its
// assets are read (only then are they inputs of the run): something to write, each output's
// kind by its extension, a place each may be written (not an input, not a device, in a folder
// that takes a new file) and no two outputs naming one file, through links or not. Everything a
// failed check would have written is then never started.
void checkOutputs(const RenderOptions& o) {
    if (o.png.empty() && o.exr.empty() && o.timings.empty() && !o.printTimings && o.graphDot.empty())
        throw Error("render", "nothing to write: give -o PNG, --exr EXR, --timings JSON or --print-timings");
    struct Output {
        const std::string& path;
        const char* flag;
        std::initializer_list<const char*> extensions;  // empty: an image (asset/image.h decides)
    };
    const Output outputs[] = {
        {o.png, "-o", {}}, {o.exr, "--exr", {".exr"}}, {o.timings, "--timings", {".json"}}, {o.graphDot, "--graph", {".dot", ".gv"}}};
    std::map<std::filesystem::path, const char*> targets;
    for (const Output& out : outputs) {
        const std::string& path = out.path;
        if (path.empty()) continue;
        std::filesystem::path target = checkOutputWritable(path);
        if (out.extensions.size() == 0) checkImageExtension(path);
        else requireExtension(path, out.flag, out.extensions);
        std::error_code ec;
        auto [it, fresh] = targets.emplace(std::filesystem::weakly_canonical(target, ec), out.flag);
        if (!fresh) throw Error(path, fmt::format("is also the output of {}: two outputs cannot share one file", it->second));
    }
}

// The same for a sequence: the first frame's file in --frames-dir (the folder may not exist yet)
// and the video.
void checkSequenceOutputs(const RenderOptions& o) {
    (void)checkOutputWritable(std::filesystem::path(o.framesDir) / "frame_00000.png");
    if (o.video.empty()) return;
    requireExtension(o.video, "--video", {".mp4"});
    (void)checkOutputWritable(o.video);
}

StillRender renderFrames(const RenderOptions& o, Scene& scene, render::Renderer& renderer, const gpu::Context& ctx) {
    render::FrameRequest req;
    req.width = uint32_t(o.width);
    req.height = uint32_t(o.height);
    req.readLdr = !o.png.empty();
    req.readHdr = !o.exr.empty();
    req.debugView = o.debugView;
    // lavapipe's timestamps don't bracket compute work: time passes one by one on the host there.
    req.serialTiming = ctx.info().type == "cpu";
    req.frameTime = 1.0f / o.fps;
    // The ground truth of the AO: traced once, for the scene as it is in the last frame (the one
    // written), at the output's pixels.
    Image tracedAo;
    if (o.aoRays > 0) {
        animateScene(scene, o.time + float(o.frames - 1) / o.fps);
        if (scene.render.aa == AntiAliasing::ssaa || scene.render.resolutionScale < 1.0f)
            throw Error("--ao-rays", "traces at the output's pixels: not with render.aa = ssaa or render.resolution_scale < 1");
        tracedAo =
            app::tracedLitVisibility(scene, scene.camera, o.width, o.height, o.aoRays, renderer.postSettings().get<post::AoSettings>());
        req.ambientOcclusion = &tracedAo;
    }
    StillRender r;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < o.frames; ++i) {
        animateScene(scene, o.time + float(i) / o.fps);
        r.result = renderer.render(req);
    }
    r.wallMsPerFrame = Ms(std::chrono::steady_clock::now() - t0).count() / o.frames;
    return r;
}

// --accumulate: the last frame as the ground truth of the camera effect that is on, the mean in
// HDR of N renders with it off (app/lens_study.h); the PNG is its display encoding
// (analysis::displayEncode: what the tone mapper's aces_fitted at exposure 0 gives).
void accumulateCameraEffect(const RenderOptions& o, Scene& scene, render::Renderer& r, StillRender& still) {
    const post::ChainSettings& s = r.postSettings();
    const bool dof = s.enabled("dof"), blur = post::findEffect("motion_blur") && s.enabled("motion_blur");
    if (dof == blur)
        throw Error("--accumulate",
                    dof ? "one camera effect at a time: dof or motion_blur, not both"
                        : "renders the truth of dof or motion_blur: turn one on (--effects dof, --set post.dof.enabled=true)");
    if (dof && s.get<post::DofSettings>().autofocus)
        throw Error("--accumulate", "the reference focuses at a distance: not with dof.autofocus (set dof.focus_distance)");
    const uint32_t w = uint32_t(o.width), h = uint32_t(o.height);
    const float last = o.time + float(o.frames - 1) / o.fps;
    Image mean;
    if (dof) {
        study::Aperture a = study::dofAperture(scene, s);
        mean = study::accumulateDepthOfField(r, scene.camera, a.diameter, a.focusDistance, w, h, o.accumulate);
    } else {
        const Camera camera = scene.camera;
        mean = study::accumulateMotionBlur(
            r, scene, [&](float) { return camera; }, last, study::motionBlurShutter(scene, s), w, h, o.accumulate);
    }
    still.result.ldr = analysis::displayEncode(mean);
    still.result.hdr = std::move(mean);
}

}  // namespace

int runRender(const RenderOptions& o) {
    if (!o.shard.empty()) {
        (void)study::parseShard(o.shard);
        if (o.framesDir.empty())
            throw Error("--shard", "renders a range of a sequence's frames: needs --frames-dir (and --camera-path or --frames)");
        if (!o.video.empty())
            throw Error("--video", "a shard has only some of the frames: encode once every shard is done (tools/slurm/path-merge.sh)");
    }
    if (!o.cameraPath.empty() || !o.framesDir.empty()) {
        if (o.framesDir.empty()) throw Error("--camera-path", "needs --frames-dir");
        if (!o.cameraPath.empty()) (void)loadCameraPath(o.cameraPath);  // validate before the GPU starts
        checkSequenceOutputs(o);
        if (!o.video.empty()) requireFfmpeg(o.video);  // the encoder, once, before any frame
        Scene scene = loadScene(o.scene, o.overrides, o.camera);
        checkSequenceOutputs(o);  // the scene and its assets are inputs now
        app::GpuSession gpu(contextOptions(o));
        return renderSequence(o, scene, *gpu.renderer(scene, o.effects), gpu);
    }
    checkOutputs(o);
    auto t0 = std::chrono::steady_clock::now();
    Scene scene = loadScene(o.scene, o.overrides, o.camera);
    double sceneLoadMs = Ms(std::chrono::steady_clock::now() - t0).count();
    checkOutputs(o);  // the scene, its models and textures are inputs now
    app::GpuSession gpu(contextOptions(o));
    std::unique_ptr<render::Renderer> renderer = gpu.renderer(scene, o.effects);
    StillRender r = renderFrames(o, scene, *renderer, gpu.ctx);
    if (o.accumulate > 0) accumulateCameraEffect(o, scene, *renderer, r);
    r.sceneLoadMs = sceneLoadMs;
    gpu.checkValidation();

    if (!o.png.empty()) writeImage(o.png, r.result.ldr);
    if (!o.exr.empty()) writeExr(o.exr, r.result.hdr);
    if (!o.graphDot.empty()) writeFileAtomic(o.graphDot, renderer->graphDot());
    if (!o.timings.empty()) writeFileAtomic(o.timings, timingsJson(o, scene, *renderer, gpu.ctx, r).dump(2) + "\n");
    if (o.printTimings) printTimings(o, gpu.ctx, r);
    return 0;
}

int runDevices() {
    for (const gpu::DeviceInfo& d : gpu::Context::listDevices())
        std::printf("%s (%s, Vulkan %u.%u, %s)\n", d.name.c_str(), d.type.c_str(), VK_API_VERSION_MAJOR(d.apiVersion),
                    VK_API_VERSION_MINOR(d.apiVersion), d.driver.c_str());
    return 0;
}

}  // namespace afterglow
