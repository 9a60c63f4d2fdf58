#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "app/commands.h"
#include "asset/camera_path.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "gpu/shader.h"
#include "render/renderer.h"

namespace afterglow {

static gpu::ContextOptions contextOptions(const RenderOptions& o) {
    gpu::ContextOptions c = o.gpu;
    if (const char* v = std::getenv("AFTERGLOW_VALIDATE"); v && std::string(v) == "1") c.validate = true;
    c.maxDeviceMemory = o.maxGpuMemoryMiB << 20;
    return c;
}

static int renderCameraPath(const RenderOptions& o, render::Renderer& renderer, gpu::Context& ctx) {
    CameraPath path = loadCameraPath(o.cameraPath);
    if (o.framesDir.empty()) throw Error("--camera-path", "needs --frames-dir");
    namespace fs = std::filesystem;
    fs::create_directories(o.framesDir);
    int frames = std::max(1, int(std::floor(path.duration() * path.fps)) + 1);
    render::FrameRequest req;
    req.width = uint32_t(o.width);
    req.height = uint32_t(o.height);
    for (int i = 0; i < frames; ++i) {
        req.camera = path.at(float(i) / path.fps);
        render::FrameResult f = renderer.render(req);
        writePng(fs::path(o.framesDir) / fmt::format("frame_{:05d}.png", i), f.ldr);
        std::fprintf(stderr, "\rframe %d/%d", i + 1, frames);
    }
    std::fprintf(stderr, "\n");
    if (ctx.validationEnabled() && ctx.validationMessages() > 0)
        throw Error("validation", fmt::format("{} validation message(s); see the log above", ctx.validationMessages()));
    if (!o.video.empty()) {
        if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) throw Error(o.video, "ffmpeg not found (Debian: apt-get install ffmpeg)");
        fs::path target = checkOutputPath(o.video);
        fs::path tmp = target;
        tmp += ".tmp.mp4";
        std::string cmd = fmt::format("ffmpeg -loglevel error -y -framerate {} -i '{}/frame_%05d.png' -c:v libx264 -pix_fmt yuv420p '{}'",
                                      path.fps, o.framesDir, tmp.string());
        if (std::system(cmd.c_str()) != 0) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw Error(o.video, "ffmpeg failed to encode the frames");
        }
        fs::rename(tmp, target);
    }
    std::printf("rendered %d frames to %s%s\n", frames, o.framesDir.c_str(), o.video.empty() ? "" : (" and " + o.video).c_str());
    return 0;
}

int runRender(const RenderOptions& o) {
    if (!o.cameraPath.empty()) {
        (void)loadCameraPath(o.cameraPath);  // validate before the GPU starts
        Scene scene = loadScene(o.scene, o.overrides);
        gpu::Context ctx(contextOptions(o));
        gpu::ShaderCompiler compiler(gpu::ShaderCompiler::defaultRoot(), gpu::ShaderCompiler::defaultCacheDir());
        render::Renderer renderer(ctx, compiler, scene);
        if (!o.effects.empty()) post::applyEffectList(renderer.postSettings(), o.effects);
        return renderCameraPath(o, renderer, ctx);
    }
    if (o.png.empty() && o.exr.empty() && o.timings.empty() && !o.printTimings && o.graphDot.empty())
        throw Error("render", "nothing to write: give -o PNG, --exr EXR, --timings JSON or --print-timings");
    if (!o.png.empty()) checkImageExtension(o.png);
    auto t0 = std::chrono::steady_clock::now();
    Scene scene = loadScene(o.scene, o.overrides);
    auto t1 = std::chrono::steady_clock::now();
    // Refuse unsafe outputs (an input, a device) before spending the GPU time; the writers check again.
    for (const std::string& out : {o.png, o.exr, o.timings, o.graphDot})
        if (!out.empty()) (void)checkOutputPath(out);

    gpu::Context ctx(contextOptions(o));
    gpu::ShaderCompiler compiler(gpu::ShaderCompiler::defaultRoot(), gpu::ShaderCompiler::defaultCacheDir());
    render::Renderer renderer(ctx, compiler, scene);
    if (!o.effects.empty()) post::applyEffectList(renderer.postSettings(), o.effects);
    render::FrameRequest req;
    req.width = uint32_t(o.width);
    req.height = uint32_t(o.height);
    req.readLdr = !o.png.empty();
    req.readHdr = !o.exr.empty();
    req.debugView = o.debugView;
    // lavapipe's timestamps don't bracket compute work: time passes one by one on the host there.
    req.serialTiming = ctx.info().type == "cpu";
    render::FrameResult result;
    auto t2 = std::chrono::steady_clock::now();
    for (int i = 0; i < o.frames; ++i) result = renderer.render(req);
    auto t3 = std::chrono::steady_clock::now();

    if (ctx.validationEnabled() && ctx.validationMessages() > 0)
        throw Error("validation", fmt::format("{} validation message(s); see the log above", ctx.validationMessages()));

    if (!o.png.empty()) writeImage(o.png, result.ldr);
    if (!o.exr.empty()) writeExr(o.exr, result.hdr);
    if (!o.graphDot.empty()) writeFileAtomic(o.graphDot, renderer.graphDot());
    using ms = std::chrono::duration<double, std::milli>;
    if (!o.timings.empty()) {
        Json j;
        j["scene"] = o.scene;
        j["device"] = ctx.info().name;
        j["driver"] = ctx.info().driver;
        j["width"] = o.width;
        j["height"] = o.height;
        j["frames"] = o.frames;
        j["settings"] = {{"render", writeSettings(scene.render)}, {"post", post::writeChainSettings(renderer.postSettings())}};
        Json passes = Json::array();
        for (auto& t : result.timings) passes.push_back({{"name", t.name}, {"ms", t.ms}});
        j["passes"] = passes;
        j["timing"] = result.serialTiming ? "serial wall time per pass" : "GPU timestamps";
        j["gpu_ms"] = result.gpuMs;
        j["wall_ms_per_frame"] = ms(t3 - t2).count() / o.frames;
        j["memory"] = {{"transient_bytes", result.transientBytes},
                       {"transient_bytes_without_aliasing", result.transientBytesWithoutAliasing},
                       {"persistent_bytes", result.persistentBytes}};
        writeFileAtomic(o.timings, j.dump(2) + "\n");
    }
    if (o.printTimings) {
        std::printf("%s on %s, %dx%d (scene load %.0f ms, %d frame(s))\n", o.scene.c_str(), ctx.info().name.c_str(), o.width,
                    o.height, ms(t1 - t0).count(), o.frames);
        for (auto& t : result.timings) std::printf("  %-24s %8.3f ms\n", t.name.c_str(), t.ms);
        std::printf("  %-24s %8.3f ms  (%s)\n", "total", result.gpuMs,
                    result.serialTiming ? "each pass submitted alone and timed on the host" : "GPU timestamps");
        std::printf("  transient memory %.1f MiB (%.1f MiB without aliasing), persistent %.1f MiB\n",
                    result.transientBytes / 1048576.0, result.transientBytesWithoutAliasing / 1048576.0,
                    result.persistentBytes / 1048576.0);
        if (!o.png.empty()) std::printf("wrote %s\n", o.png.c_str());
        if (!o.exr.empty()) std::printf("wrote %s\n", o.exr.c_str());
    }
    return 0;
}

int runDevices() {
    for (const gpu::DeviceInfo& d : gpu::Context::listDevices())
        std::printf("%s (%s, Vulkan %u.%u, %s)\n", d.name.c_str(), d.type.c_str(), VK_API_VERSION_MAJOR(d.apiVersion),
                    VK_API_VERSION_MINOR(d.apiVersion), d.driver.c_str());
    return 0;
}

}  // namespace afterglow
