#pragma once
// The study's temporal part: every anti-aliasing method rendered along a camera path (an orbit of
// the scene's camera; the scene's animations play), each frame against that frame supersampled
// 4×4. Per method: the error, the flicker (how much consecutive frames differ beyond how much
// the reference's do), the ghosting (error where the reference marks a surface as newly
// uncovered) and the GPU time. Temporal methods carry their history from frame to frame.
#include <functional>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "asset/scene.h"
#include "gpu/context.h"
#include "gpu/shader.h"

namespace afterglow::study {

struct TemporalOptions {
    std::string scene;
    std::string camera;  // the scene's camera to orbit (name or index)
    std::vector<std::string> overrides;
    int width = 320, height = 180;
    int frames = 16;                // rendered along the path
    float degreesPerFrame = 1.0f;   // the orbit's speed about the target
    float fps = 30.0f;              // scene time per frame (animations)
    double pixelsPerDegree = 67.0;  // FLIP
    bool serialTiming = false;
};

// The methods: none, each image-space anti-aliasing effect (each TAA variant), TAA upscaling at
// 0.75 and 0.5, MSAA 4× (where supported) and SSAA 2×2. `progress` is told each method's name.
std::vector<analysis::TemporalRow> temporalStudy(gpu::Context& ctx, gpu::ShaderCompiler& compiler, const TemporalOptions& o,
                                                 const std::function<void(const std::string&)>& progress);
// The steps temporalStudy reports to `progress` (the reference, then each method).
size_t temporalSteps(const gpu::Context& ctx);
// Frames measured of `frames` rendered: the first ones give a temporal method its history.
int temporalMeasuredFrames(int frames);

}  // namespace afterglow::study
