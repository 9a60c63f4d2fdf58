#pragma once
// The study's camera part: depth of field and motion blur, each variant against the exact
// reference a rasterizer can make itself, the average of many renders (Haeberli & Akeley 1990,
// the accumulation buffer):
//  - depth of field: the camera moved over its aperture disk (Vogel's spiral: uniform in area),
//    each view sheared so that the focus plane stays where it is (the thin lens, exactly);
//  - motion blur: the scene's camera orbiting its target, rendered at times spread over the
//    shutter interval centred on the frame.
// Both average linear HDR with only the effect under study changing; the entries compare display
// encodings of the HDR (analysis::displayEncode). Depth of field's error is also split into the
// in-focus pixels (circle of confusion under a pixel) and the rest.
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "asset/scene.h"
#include "gpu/context.h"
#include "gpu/shader.h"
#include "post/chain.h"

namespace afterglow::render {
class Renderer;
}

namespace afterglow::study {

// Point i of n on the unit disk (Vogel 1979: radius √((i+½)/n), golden-angle steps).
glm::vec2 diskSample(int i, int n);

// The camera moved by `onAperture` (metres, along its right and up) with the jitter (pixels of a
// w×h image) that shears its projection so that points at `focusDistance` stay where they were.
struct ShearedView {
    Camera camera;
    glm::vec2 jitter{0.0f};
};
ShearedView apertureView(const Camera& c, glm::vec2 onAperture, float focusDistance, uint32_t w, uint32_t h);

// The HDR image (after the chain's HDR part) averaged over n renders of `r` with the camera over
// an aperture of this diameter, focused at `focusDistance`. Depth of field, motion blur and TAA
// are switched off for the renders (and restored).
Image accumulateDepthOfField(render::Renderer& r, const Camera& c, float apertureDiameter, float focusDistance, uint32_t w, uint32_t h,
                             int n);
// The same over n times spread evenly over `shutter` seconds centred on `time`: `scene` (the
// renderer's) is animated to each and `cameraAt` gives the camera then.
Image accumulateMotionBlur(render::Renderer& r, Scene& scene, const std::function<Camera(float)>& cameraAt, float time, float shutter,
                           uint32_t w, uint32_t h, int n);

// The aperture's diameter (m) and the focus distance (m) the study and `render --accumulate` use:
// the scene's lens, or dof.aperture / dof.focus_distance where the chain sets them.
struct Aperture {
    float diameter = 0.0f, focusDistance = 1.0f;
};
Aperture dofAperture(const Scene& scene, const post::ChainSettings& chain);
// The shutter time (s): the lens's times motion_blur.shutter_scale.
float motionBlurShutter(const Scene& scene, const post::ChainSettings& chain);

struct LensOptions {
    std::string scene;
    std::string camera;  // the scene's camera to start from (name or index)
    std::vector<std::string> overrides;
    int width = 320, height = 180;
    int samples = 128;             // renders per reference
    float degreesPerFrame = 4.0f;  // motion blur: the camera's orbit about its target
    float fps = 60.0f;
    double pixelsPerDegree = 67.0;
    bool serialTiming = false;
};

// The entries (camera "cam0"): each reference, each variant of dof and motion_blur against its
// reference, and the frame without the effect against it. `progress` is told each step.
std::vector<analysis::StudyEntry> lensStudy(gpu::Context& ctx, gpu::ShaderCompiler& compiler, const LensOptions& o,
                                            const std::function<void(const std::string&)>& progress);
size_t lensSteps();

}  // namespace afterglow::study
