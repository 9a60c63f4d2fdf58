#include "app/viewer_state.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

#include "core/error.h"
#include "core/file.h"
#include "core/log.h"

namespace afterglow::view {

std::string timestampName() {
    std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&now));
    return buf;
}

double FrameStats::passTotalMs() const {
    double t = 0.0;
    for (const graph::PassTiming& p : passes) t += p.ms;
    return t;
}

double FrameStats::medianFrameMs() const {
    if (frameMs.empty()) return 0.0;
    std::vector<float> s(frameMs.begin(), frameMs.end());
    std::nth_element(s.begin(), s.begin() + long(s.size() / 2), s.end());
    return s[s.size() / 2];
}

ViewerState::ViewerState(const Options& o, Scene& s, gpu::Context& c, gpu::ShaderCompiler& sc)
    : options(o), scene(s), ctx(c), compiler(sc), camera(s.camera) {
    renderer = std::make_unique<render::Renderer>(ctx, compiler, scene);
    settingsB = renderer->postSettings();
    memory.reserve(1024);
    if (o.targetFrameMs > 0.0f) setTargetFrameMs(o.targetFrameMs);
}

void ViewerState::setTargetFrameMs(float ms) {
    dynamicResolution.targetMs = ms;
    if (ms <= 0.0f) return;
    dynamicResolution.scale = scene.render.resolutionScale;
    post::selectAntiAliasing(renderer->postSettings(), "taa");
    post::selectAntiAliasing(settingsB, "taa");
    status = fmt::format("dynamic resolution: holding {:.0f} ms (TAA on)", ms);
}

void ViewerState::holdFrameTime(float frameMs) {
    // The renderer reads the scale every frame: changing it rebuilds the graph, not the renderer.
    if (dynamicResolution.update(frameMs)) scene.render.resolutionScale = dynamicResolution.scale;
}

void ViewerState::setSplit(bool on) {
    if (on && !split) settingsB = renderer->postSettings();
    split = on;
}

void ViewerState::addKeyframe() {
    float t = recorder.add(camera.camera(), clock);
    status = fmt::format("keyframe {} at {:.2f} s", recorder.path.keys.size(), t);
}

void ViewerState::play() {
    playing = recorder.path.keys.size() >= 2;
    playTime = 0.0f;
}

void ViewerState::rebuildIfRenderChanged(const Json& before) {
    // The scale is read by the renderer every frame: moving it needs no new renderer.
    Json now = writeSettings(scene.render), was = before;
    now.erase("resolution_scale");
    was.erase("resolution_scale");
    if (now == was) return;
    post::ChainSettings keep = renderer->postSettings();
    vkDeviceWaitIdle(ctx.device());
    rendererB.reset();
    renderer = std::make_unique<render::Renderer>(ctx, compiler, scene);
    renderer->postSettings() = keep;
}

void ViewerState::applySetting(const std::string& assignment, const std::string& source) { applySettings({assignment}, source); }

void ViewerState::applySettings(const std::vector<std::string>& assignments, const std::string& source) {
    Json before = writeSettings(scene.render);
    Json doc = {{"render", before}, {"post", post::writeChainSettings(renderer->postSettings())}};
    for (const std::string& a : assignments) applyOverride(doc, a, "post", {"render", "post"});
    readSettings(doc["render"], "render", source, scene.render);
    renderer->postSettings() = post::readChainSettings(doc["post"], source);
    rebuildIfRenderChanged(before);
}

void ViewerState::focusAt(glm::vec2 uv) {
    uv = glm::clamp(uv, 0.0f, 1.0f);
    applySettings({"post.dof.autofocus=true", fmt::format("post.dof.focus_x={}", uv.x), fmt::format("post.dof.focus_y={}", uv.y)},
                  "click to focus");
    if (!renderer->postSettings().enabled("dof")) log::info("focus point set at ({:.3f}, {:.3f}); depth of field (dof) is off", uv.x, uv.y);
}

void ViewerState::reloadShaders() {
    ++reloads;
    try {
        renderer->pipelines().reloadAll();
        if (rendererB) rendererB->pipelines().reloadAll();
        status = "shaders reloaded";
        std::printf("shaders reloaded\n");
    } catch (const Error& e) {
        // The last good pipelines keep running; the compiler's message goes to the panel.
        status = std::string("shader reload failed: ") + e.what();
        std::printf("shader reload failed: %s\n", e.what());
    }
    std::fflush(stdout);
}

bool ViewerState::saveText(const std::string& file, const std::string& text) {
    try {
        writeFileAtomic(file, text);
        status = "saved " + file;
        return true;
    } catch (const Error& e) {
        status = e.what();
        log::error("{}", e.what());
        return false;
    }
}

void ViewerState::savePath(const std::string& file) {
    if (!saveText(file, cameraPathJson(recorder.path).dump(2) + "\n")) return;
    std::printf("camera path %s\n", file.c_str());
    std::fflush(stdout);
}

void ViewerState::sampleMemory(const std::string& file) {
    MemorySample m{frame, heapInUseBytes(), currentRssBytes(), ctx.allocatedBytes(), ownedHeap(), ctx.liveObjects()};
    memory.push_back(m);
    Json all = Json::array();
    for (const MemorySample& s : memory)
        all.push_back({{"frame", s.frame},
                       {"heap_in_use_bytes", s.heapInUse},
                       {"host_rss_bytes", s.rss},
                       {"device_bytes", s.device},
                       {"owned_heap_counted", ownedHeapCounted()},
                       {"owned_heap_bytes", s.owned.bytes},
                       {"owned_heap_blocks", s.owned.blocks},
                       {"gpu_objects", s.gpuObjects}});
    saveText(file, all.dump(1) + "\n");
}

void ViewerState::printCamera() const {
    Camera c = camera.camera();
    Json j = {{"camera",
               {{"position", {c.position.x, c.position.y, c.position.z}},
                {"target", {c.target.x, c.target.y, c.target.z}},
                {"fov", c.fov},
                {"near", c.zNear},
                {"far", c.zFar}}}};
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
}

void ViewerState::printTimings() const {
    Json passes = Json::object();
    for (const graph::PassTiming& p : stats.passes) passes[p.name] = p.ms;
    Json j = {{"timings",
               {{"mode", stats.serial ? "serial" : "gpu"},
                {"passes", passes},
                {"total_ms", stats.passTotalMs()},
                {"render_ms", stats.renderMs}}}};
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
}

}  // namespace afterglow::view
