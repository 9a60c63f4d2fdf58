#include "post/vignette.h"

namespace afterglow::post {

namespace {

// params: [0] mid point, feather, roundness, intensity; [1] colour. Read by shaders/post/vignette.hlsli.
void vignetteParams(const VignetteSettings& s, const FrameInputs&, glm::vec4* out) {
    out[0] = {s.midPoint, s.feather, s.roundness, s.intensity};
    out[1] = glm::vec4(glm::clamp(s.color, glm::vec3(0.0f), glm::vec3(1.0f)), 0.0f);
}

}  // namespace

Effect vignetteEffect() {
    return makePointwiseEffect<VignetteSettings>("vignette", Stage::Display, "darkens (or tints) the corners with a radial falloff",
                                                 "post/vignette.hlsli", "vignette", 2, vignetteParams);
}

}  // namespace afterglow::post
