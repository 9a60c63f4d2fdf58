#include "post/film_grain.h"

namespace afterglow::post {

namespace {

// params: [0] intensity, size, response, colored; [1] animated, seed. Read by shaders/post/film_grain.hlsli.
void filmGrainParams(const FilmGrainSettings& s, const FrameInputs&, glm::vec4* out) {
    out[0] = {s.intensity, s.size, s.response, s.colored ? 1.0f : 0.0f};
    out[1] = {s.animated ? 1.0f : 0.0f, float(s.seed), 0.0f, 0.0f};
}

}  // namespace

Effect filmGrainEffect() {
    return makePointwiseEffect<FilmGrainSettings>("film_grain", Stage::Display,
                                                  "luminance-dependent grain, reproducible per frame index and animated over frames",
                                                  "post/film_grain.hlsli", "filmGrain", 2, filmGrainParams);
}

}  // namespace afterglow::post
