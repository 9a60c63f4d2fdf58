#pragma once
// What every post-process unit sees: the graph, the device, pipelines and samplers, and the
// frame's named inputs. An effect adds its passes and returns its output resource.
#include <glm/glm.hpp>

#include "gpu/pipeline.h"
#include "gpu/resources.h"
#include "graph/graph.h"

namespace afterglow::post {

struct FrameInputs {
    graph::ResourceId hdr = -1;       // linear HDR colour (RGBA16F)
    graph::ResourceId depth = -1;     // reversed-Z depth
    graph::ResourceId normal = -1;    // view-space normal, octahedral (RG)
    graph::ResourceId material = -1;  // roughness, metallic/Ks, reflectivity, model
    uint32_t width = 0, height = 0;
    glm::mat4 view{1}, proj{1}, invProj{1};
};

struct PostContext {
    gpu::Context& ctx;
    gpu::PipelineCache& pipelines;
    gpu::Samplers& samplers;
    graph::RenderGraph& graph;
    const FrameInputs& frame;
};

}  // namespace afterglow::post
