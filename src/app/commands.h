#pragma once
#include <string>
#include <vector>

#include "gpu/context.h"

namespace afterglow {

struct RenderOptions {
    std::string scene;
    std::string camera;  // --camera: a name or index of the scene's cameras; empty = the first
    std::string png, exr, timings, graphDot;
    std::string effects;                       // empty = as the scene says
    std::string cameraPath, framesDir, video;  // render a camera path to frames (and an MP4)
    std::string shard;                         // "i/N": only the i-th of N ranges of the sequence's frames
    std::string debugView;                     // a graph resource to output instead of the image
    int aoRays = 0;                            // > 0: light the ambient with ray-traced AO of this many rays per pixel
    int accumulate = 0;                        // > 0: the accumulation truth of dof or motion_blur, this many renders
    int width = 1280, height = 720;
    int frames = 1;
    float time = 0.0f;  // the scene's time (s) at the first frame; each further frame is 1/fps later
    float fps = 60.0f;
    bool printTimings = false;
    std::vector<std::string> overrides;
    gpu::ContextOptions gpu;
    uint64_t maxGpuMemoryMiB = 0;
};

int runRender(const RenderOptions& o);
int runDevices();
// The effect registry as a table (name, stage, variants, what it does), or the names alone.
int runEffects(bool namesOnly);

}  // namespace afterglow
