#pragma once
// `afterglow study`: what each post-process changes (PSNR / SSIM / FLIP against the baseline or
// a ground-truth reference) and what it costs (GPU ms), as an HTML report plus JSON and CSV.
#include <string>
#include <vector>

#include "gpu/context.h"

namespace afterglow::study {

struct Options {
    std::string scene;
    std::string camera;  // --camera: the scene's camera to study (name or index); empty = the first
    std::string output = "study";
    int width = 320, height = 180;
    int cameras = 1;
    int temporalFrames = 16;  // the temporal part's path length (0: skip it)
    float temporalDegreesPerFrame = 1.0f;
    int lensSamples = 128;  // renders per accumulation reference of the camera part (0: skip it)
    // The parts to run (effects, reflections, ao, lens, temporal); empty: all of them.
    std::vector<std::string> parts;
    double pixelsPerDegree = 67.0;
    std::vector<std::string> overrides;
    std::string commandLine;
    gpu::ContextOptions gpu;
};

int run(const Options& o);

}  // namespace afterglow::study
