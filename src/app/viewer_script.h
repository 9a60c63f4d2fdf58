#pragma once
// Scripted viewer sessions (for tests and reproducible demos): events keyed by frame number, so a
// script plays the same on any machine (the viewer then advances time by 1/60 s per frame).
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace afterglow::view {

struct ScriptEvent {
    int frame = 0;
    std::string action;  // key | mouse | screenshot | window_screenshot | toggle | set | resize | minimize | restore |
                         // split | print_camera | print_timings | reload_shaders | add_keyframe | play_path |
                         // save_path | debug_view | debug_exposure | memory | frame_scene | wait_reloads | quit
    std::string text;    // key name, path, effect, assignment
    bool down = true;
    glm::vec2 xy{0.0f};
    float value = 0.0f;  // debug_exposure: EV; wait_reloads: the count of shader reloads to wait for
};

// Throws Error(path, ...) on malformed scripts.
std::vector<ScriptEvent> loadScript(const std::string& path);

}  // namespace afterglow::view
