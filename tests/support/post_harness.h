#pragma once
// Runs one post-process unit on a CPU-made HDR image: upload, import into a graph, add the
// effect, read the result back. Tests effects in isolation from the scene passes.
#include <functional>
#include <vector>

#include "post/effect.h"
#include "post/registry.h"
#include "support/gpu_fixture.h"

namespace afterglow::test {

// `hdr` is width*height RGBA floats; returns the effect's output as floats (RGBA8 outputs are
// returned in 0..1). `frameIndex` is the frame's FrameParams::index; `prepare` may add inputs
// (depth, matrices) to the frame before the effect is added.
using PrepareFrame = std::function<void(graph::RenderGraph&, post::FrameInputs&)>;
std::vector<float> runEffect(const std::vector<float>& hdr, uint32_t width, uint32_t height,
                             const std::function<graph::ResourceId(post::PostContext&, graph::ResourceId)>& effect, int frames = 1,
                             uint32_t frameIndex = 0, const PrepareFrame& prepare = {});

// Registered pointwise effects (name, settings) run as one fused pass (post::addPointwisePass).
std::vector<float> runPointwise(const std::vector<float>& hdr, uint32_t width, uint32_t height,
                                const std::vector<std::pair<std::string, const post::EffectSettings*>>& steps, uint32_t frameIndex = 0);

// A width×height RGBA image of one colour, and pixel (x, y)'s RGB of an RGBA float image.
std::vector<float> uniformImage(uint32_t width, uint32_t height, glm::vec3 c);
inline glm::vec3 rgbAt(const std::vector<float>& img, uint32_t width, uint32_t x, uint32_t y) {
    const float* p = &img[(size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2]};
}

}  // namespace afterglow::test
