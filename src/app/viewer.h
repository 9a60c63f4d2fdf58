#pragma once
// `afterglow view`: the same renderer in an SDL2 window with a Vulkan swapchain, a free camera,
// a Dear ImGui panel generated from the settings structs, per-pass timings, an A/B split view,
// screenshots, and a scripted mode for tests.
#include <string>

#include "gpu/context.h"

namespace afterglow::view {

struct Options {
    std::string scene;
    std::string camera;  // --camera: a name or index of the scene's cameras
    int width = 1280, height = 720;
    bool vsync = true;
    std::string script;  // JSON file of timed events (see docs/viewer.md)
    std::string screenshotDir = ".";
    std::vector<std::string> overrides;
    float targetFrameMs = 0.0f;  // dynamic resolution's target (0 = off)
    gpu::ContextOptions gpu;
};

int run(const Options& o);

}  // namespace afterglow::view
