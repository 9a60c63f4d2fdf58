// `afterglow view`: start-up, then one loop of input → time → UI → render → present.
#include "app/viewer.h"

#include <fmt/format.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "app/frame_clock.h"
#include "app/gpu_session.h"
#include "app/viewer_input.h"
#include "app/viewer_panel.h"
#include "app/viewer_state.h"
#include "app/viewer_window.h"
#include "asset/image.h"
#include "core/error.h"
#include "core/log.h"

namespace afterglow::view {

namespace {

using Clock = std::chrono::steady_clock;

// The per-frame steps, over the pieces run() set up.
struct Loop {
    ViewerState& st;
    Window& window;
    Swapchain& sc;
    UiLayer& ui;
    Presenter& presenter;
    const std::vector<ScriptEvent>& script;
    size_t nextEvent = 0;
    bool haveSwapchain = false;
    gpu::ShaderWatcher watcher;
    Clock::time_point lastWatch = Clock::now(), last = Clock::now();
    FrameClock motionClock;
    double dt = 0.0;  // this frame's time step (seconds)

    CameraInput input() {
        CameraInput in = st.held;
        SDL_Event ev;
        while (SDL_PollEvent(&ev))
            if (handleSdlEvent(st, ev, in, window)) haveSwapchain = false;
        while (nextEvent < script.size() && script[nextEvent].frame <= st.frame) {
            const ScriptEvent& e = script[nextEvent++];
            if (e.action == "wait_reloads") waitForReloads(int(e.value));
            else applyScriptEvent(st, e, in, window);
        }
        return in;
    }

    // A script's wait_reloads: the frame holds until the watcher has tried `count` shader reloads
    // since the start, so a script that edits shaders plays the same however long a frame or a
    // compile takes. After 120 s it gives up and says so; the script then goes on.
    void waitForReloads(int count) {
        const Clock::time_point start = Clock::now();
        while (st.reloads < count && Clock::now() - start < std::chrono::seconds(120)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            watchShaders(Clock::now());
        }
        if (st.reloads < count) log::error("script: wait_reloads {}: only {} shader reload(s) after 120 s", count, st.reloads);
    }

    void watchShaders(Clock::time_point now) {
        if (!st.reloadNow && now - lastWatch < std::chrono::milliseconds(500)) return;  // edits apply within a second
        lastWatch = now;
        if (watcher.changed() || st.reloadNow) st.reloadShaders();
        st.reloadNow = false;
    }

    // Scripts advance time by exactly 1/60 s a frame (they play the same anywhere); otherwise
    // real time, with the camera moved by FrameClock's step (real time except across stalls).
    void advance(const CameraInput& in, Clock::time_point now) {
        double real = std::chrono::duration<double>(now - last).count();
        last = now;
        dt = script.empty() ? real : 1.0 / 60.0;
        st.camera.update(in, float(script.empty() ? motionClock.tick(real) : dt));
        st.clock += dt;
        ++st.frame;
    }

    bool ensureSwapchain() {
        if (haveSwapchain) return true;
        glm::ivec2 d = window.drawableSize();
        haveSwapchain = d.x > 0 && d.y > 0 && sc.create(uint32_t(d.x), uint32_t(d.y), st.options.vsync);
        if (haveSwapchain) ++st.swapchainRebuilds;
        return haveSwapchain;
    }

    render::FrameRequest request() {
        render::FrameRequest req;
        req.width = sc.extent.width;
        req.height = sc.extent.height;
        req.camera = st.camera.camera();
        if (st.playing) {
            st.playTime += float(dt);
            req.camera = st.recorder.path.at(st.playTime);
            req.camera->lens = st.camera.camera().lens;  // a path moves the pose; the lens is the scene's
            if (st.playTime >= st.recorder.path.duration()) st.playing = false;
        }
        if (!st.scene.animations.empty()) animateScene(st.scene, st.animating ? st.sceneTime += float(dt) : st.sceneTime);
        req.readLdr = true;
        req.readHdr = st.shotExr && !st.pendingShot.empty();
        req.debugView = st.debugView;
        req.debugExposure = st.debugExposure;
        req.serialTiming = st.ctx.info().type == "cpu";       // as render and bench time it
        req.frameTime = dt > 0.0 ? float(dt) : 1.0f / 60.0f;  // auto exposure adapts in real time
        return req;
    }

    // Renders A (and B when split). false: a bad setting from the panel; it says why, and the
    // viewer keeps running.
    bool render(const render::FrameRequest& req, render::FrameResult& fa) {
        try {
            auto t0 = Clock::now();
            fa = st.renderer->render(req);
            st.stats.renderMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            st.stats.passes = fa.timings;
            st.stats.serial = fa.serialTiming;
            if (st.split) {
                if (!st.rendererB) st.rendererB = std::make_unique<render::Renderer>(st.ctx, st.compiler, st.scene);
                st.rendererB->postSettings() = st.settingsB;
                st.rendererB->render(req);
            }
            return true;
        } catch (const Error& e) {
            st.status = e.what();
            log::error("{}", e.what());
            return false;
        }
    }

    void present(const render::FrameResult& fa) {
        PresentInput in;
        in.a = st.renderer->displayImage();
        in.b = st.split && st.rendererB ? st.rendererB->displayImage() : nullptr;
        in.divider = st.divider;
        in.readWindow = !st.pendingWindowShot.empty();
        Image shown;
        if (!presenter.present(sc, in, &shown)) haveSwapchain = false;
        if (!shown.u8.empty()) {
            writePng(st.pendingWindowShot, shown);
            std::printf("window screenshot %s\n", st.pendingWindowShot.c_str());
            st.pendingWindowShot.clear();
        }
        if (!st.pendingShot.empty()) saveScreenshot(fa);
        std::fflush(stdout);
    }

    // Screenshots are the rendered frame, without the UI.
    void saveScreenshot(const render::FrameResult& fa) {
        const std::string& s = st.pendingShot;
        std::string png = s.size() > 4 && s.substr(s.size() - 4) == ".png" ? s : s + ".png";
        writePng(png, fa.ldr);
        if (st.shotExr) writeExr(s + ".exr", fa.hdr);
        st.status = "saved " + png;
        std::printf("screenshot %s\n", png.c_str());
        st.pendingShot.clear();
    }

    void frame() {
        CameraInput in = input();
        Clock::time_point now = Clock::now();
        watchShaders(now);
        advance(in, now);
        if (st.quit) return;
        if (st.minimized || (SDL_GetWindowFlags(window.get()) & SDL_WINDOW_MINIMIZED) || !ensureSwapchain()) {
            SDL_Delay(10);
            return;
        }
        ui.newFrame();
        drawPanel(st, glm::vec2(window.size()), window.dpiScale(), {sc.extent.width, sc.extent.height});
        ImGui::Render();
        auto t0 = Clock::now();
        render::FrameResult fa;
        if (!render(request(), fa)) return;
        present(fa);
        st.stats.frameMs.push_back(std::chrono::duration<float, std::milli>(Clock::now() - t0).count());
        if (st.stats.frameMs.size() > 240) st.stats.frameMs.pop_front();
        st.holdFrameTime(st.stats.frameMs.back());
    }
};

}  // namespace

int run(const Options& o) {
    std::vector<ScriptEvent> script = o.script.empty() ? std::vector<ScriptEvent>{} : loadScript(o.script);
    Scene scene = loadScene(o.scene, o.overrides, o.camera);
    SdlScope sdl;
    Window window(fmt::format("afterglow — {}", scene.name), o.width, o.height);
    app::GpuSession gpu(window.vulkanOptions(o.gpu));
    gpu::Context& ctx = gpu.ctx;
    gpu::ShaderCompiler& compiler = gpu.compiler;
    Swapchain sc(ctx);
    glm::ivec2 d = window.drawableSize();
    bool haveSwapchain = sc.create(uint32_t(d.x), uint32_t(d.y), o.vsync);
    UiLayer ui(ctx, window, sc);
    Presenter presenter(ctx);
    {
        // Destroyed before the UI and the swapchain: the renderers wait for the device first.
        ViewerState st(o, scene, ctx, compiler);
        Loop loop{st, window, sc, ui, presenter, script, 0, haveSwapchain, gpu::ShaderWatcher(compiler.root())};
        while (!st.quit) loop.frame();
        std::printf("%d frames at %ux%u on %s; frame time median %.1f ms over the last %zu; %d swapchain rebuilds; resolution scale %.2f\n",
                    st.frame, sc.extent.width, sc.extent.height, ctx.info().name.c_str(), st.stats.medianFrameMs(), st.stats.frameMs.size(),
                    st.swapchainRebuilds, double(st.scene.render.resolutionScale));
    }
    if (uint32_t n = gpu.validationMessages(); n > 0) {
        std::fprintf(stderr, "error: validation: %u validation message(s); see the log above\n", n);
        return 3;
    }
    return 0;
}

}  // namespace afterglow::view
