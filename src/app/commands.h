#pragma once
#include <string>
#include <vector>

#include "gpu/context.h"

namespace afterglow {

struct RenderOptions {
    std::string scene;
    std::string png, exr, timings, graphDot;
    std::string effects;  // empty = as the scene says
    std::string cameraPath, framesDir, video;
    std::string debugView;  // a graph resource to output instead of the image  // render a camera path to frames (and an MP4)
    int width = 1280, height = 720;
    int frames = 1;
    bool printTimings = false;
    std::vector<std::string> overrides;
    gpu::ContextOptions gpu;
    uint64_t maxGpuMemoryMiB = 0;
};

int runRender(const RenderOptions& o);
int runDevices();

}  // namespace afterglow
