#include "app/viewer_input.h"

#include <imgui.h>
#include <imgui_impl_sdl.h>

#include <algorithm>
#include <filesystem>
#include <map>

namespace afterglow::view {

namespace {

void setKey(CameraInput& held, const std::string& k, bool down) {
    if (k == "w") held.forward = down;
    else if (k == "s") held.back = down;
    else if (k == "a") held.left = down;
    else if (k == "d") held.right = down;
    else if (k == "q") held.down = down;
    else if (k == "e") held.up = down;
    else if (k == "shift") held.fast = down;
}

void frameScene(ViewerState& st) {
    glm::vec3 lo, hi;
    framingBounds(st.scene, lo, hi);
    st.camera.frame(lo, hi);
}

// A key pressed (not repeated), outside the UI.
void keyPressed(ViewerState& st, SDL_Keycode k) {
    switch (k) {
        case SDLK_ESCAPE:
            st.quit = true;
            break;
        case SDLK_F12:
            st.pendingShot = (std::filesystem::path(st.options.screenshotDir) / ("afterglow-" + timestampName())).string();
            st.shotExr = true;
            break;
        case SDLK_c:
            st.printCamera();
            break;
        case SDLK_f:
            frameScene(st);
            break;
        case SDLK_o:
            st.camera.setOrbit(!st.camera.orbit());
            break;
        case SDLK_TAB:
            st.showUi = !st.showUi;
            break;
        case SDLK_k:
            st.addKeyframe();
            break;
        case SDLK_p:
            if (st.playing) st.playing = false;
            else st.play();
            break;
        default:
            break;
    }
}

void windowEvent(ViewerState& st, const SDL_WindowEvent& w, bool& resized) {
    if (w.event == SDL_WINDOWEVENT_MINIMIZED) st.minimized = true;
    if (w.event == SDL_WINDOWEVENT_RESTORED || w.event == SDL_WINDOWEVENT_SHOWN) st.minimized = false;
    if (w.event == SDL_WINDOWEVENT_SIZE_CHANGED) resized = true;
}

}  // namespace

bool handleSdlEvent(ViewerState& st, const SDL_Event& ev, CameraInput& in, const Window& window) {
    ImGui_ImplSDL2_ProcessEvent(&ev);
    const ImGuiIO& io = ImGui::GetIO();
    bool uiWantsMouse = io.WantCaptureMouse && !st.looking, uiWantsKeys = io.WantCaptureKeyboard;
    bool resized = false;
    switch (ev.type) {
        case SDL_QUIT:
            st.quit = true;
            break;
        case SDL_WINDOWEVENT:
            windowEvent(st, ev.window, resized);
            break;
        case SDL_MOUSEBUTTONDOWN:
            if (ev.button.button == SDL_BUTTON_RIGHT && !uiWantsMouse) {
                st.looking = !st.looking;
                SDL_SetRelativeMouseMode(st.looking ? SDL_TRUE : SDL_FALSE);
            }
            // Click to focus: a left click in fly mode (the left drag orbits in orbit mode, where
            // Ctrl+click focuses); while looking, at the centre of the view.
            if (ev.button.button == SDL_BUTTON_LEFT && !uiWantsMouse && (!st.camera.orbit() || (SDL_GetModState() & KMOD_CTRL))) {
                glm::vec2 size = glm::max(glm::vec2(window.size()), glm::vec2(1.0f));
                st.focusAt(st.looking ? glm::vec2(0.5f) : glm::vec2(float(ev.button.x), float(ev.button.y)) / size);
            }
            break;
        case SDL_MOUSEMOTION:
            if (st.looking || (st.camera.orbit() && (ev.motion.state & SDL_BUTTON_LMASK) && !uiWantsMouse))
                in.mouse += glm::vec2(float(ev.motion.xrel), float(ev.motion.yrel));
            if (st.split && (ev.motion.state & SDL_BUTTON_MMASK))
                st.divider = std::clamp(float(ev.motion.x) / float(std::max(1, window.size().x)), 0.0f, 1.0f);
            break;
        case SDL_MOUSEWHEEL:
            if (!uiWantsMouse) in.wheel += float(ev.wheel.y);
            break;
        case SDL_KEYDOWN:
        case SDL_KEYUP: {
            if (uiWantsKeys) break;
            bool down = ev.type == SDL_KEYDOWN;
            SDL_Keycode k = ev.key.keysym.sym;
            if (k == SDLK_LSHIFT || k == SDLK_RSHIFT) setKey(st.held, "shift", down);
            else if (k >= SDLK_a && k <= SDLK_z) setKey(st.held, std::string(1, char('a' + (k - SDLK_a))), down);
            if (down && !ev.key.repeat) keyPressed(st, k);
            break;
        }
        default:
            break;
    }
    return resized;
}

void applyScriptEvent(ViewerState& st, const ScriptEvent& e, CameraInput& in, const Window& window) {
    // One table for the whole run (built on first use), not one per event.
    using Handler = void (*)(ViewerState&, const ScriptEvent&, CameraInput&, SDL_Window*);
    static const std::map<std::string, Handler> handlers = {
        {"key", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { setKey(st.held, e.text, e.down); }},
        {"mouse", [](ViewerState&, const ScriptEvent& e, CameraInput& in, SDL_Window*) { in.mouse += e.xy; }},
        {"screenshot",
         [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.pendingShot = e.text, st.shotExr = false; }},
        {"window_screenshot", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.pendingWindowShot = e.text; }},
        {"toggle",
         [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) {
             post::ChainSettings& s = st.renderer->postSettings();
             s.setEnabled(e.text, !s.enabled(e.text));
         }},
        {"set", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.applySetting(e.text, st.options.script); }},
        {"resize", [](ViewerState&, const ScriptEvent& e, CameraInput&, SDL_Window* w) { SDL_SetWindowSize(w, int(e.xy.x), int(e.xy.y)); }},
        {"minimize", [](ViewerState&, const ScriptEvent&, CameraInput&, SDL_Window* w) { SDL_MinimizeWindow(w); }},
        {"restore", [](ViewerState&, const ScriptEvent&, CameraInput&, SDL_Window* w) { SDL_RestoreWindow(w); }},
        {"split", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.setSplit(!st.split); }},
        {"print_camera", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.printCamera(); }},
        {"print_timings", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.printTimings(); }},
        {"reload_shaders", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.reloadNow = true; }},
        {"add_keyframe", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.addKeyframe(); }},
        {"debug_view", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.debugView = e.text; }},
        {"debug_exposure", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.debugExposure = e.value; }},
        {"play_path", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.play(); }},
        {"save_path", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.savePath(e.text); }},
        {"memory", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.sampleMemory(e.text); }},
        {"frame_scene", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { frameScene(st); }},
        {"focus", [](ViewerState& st, const ScriptEvent& e, CameraInput&, SDL_Window*) { st.focusAt(e.xy); }},
        {"quit", [](ViewerState& st, const ScriptEvent&, CameraInput&, SDL_Window*) { st.quit = true; }},
    };
    auto it = handlers.find(e.action);
    if (it != handlers.end()) it->second(st, e, in, window.get());
}

}  // namespace afterglow::view
