#pragma once
// Runs one post-process unit on a CPU-made HDR image: upload, import into a graph, add the
// effect, read the result back. Tests effects in isolation from the scene passes.
#include <functional>
#include <vector>

#include "post/effect.h"
#include "support/gpu_fixture.h"

namespace afterglow::test {

// `hdr` is width*height RGBA floats; returns the effect's output as floats (RGBA8 outputs are
// returned in 0..1).
std::vector<float> runEffect(const std::vector<float>& hdr, uint32_t width, uint32_t height,
                             const std::function<graph::ResourceId(post::PostContext&, graph::ResourceId)>& effect, int frames = 1);

}  // namespace afterglow::test
