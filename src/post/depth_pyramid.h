#pragma once
// The closest-depth pyramid a hierarchical (Hi-Z) screen-space march skips empty space with
// (shaders/post/depth_pyramid.hlsl): one pass, one dispatch per level.
#include "post/effect.h"

namespace afterglow::post {

// The closest depth (reversed Z: the maximum) per cell. Level 0 is the screen padded to a
// multiple of 2^(levels-1) with the far plane, so a level-i cell is exactly 2^i pixels wide.
struct DepthPyramid {
    graph::ResourceId image = -1;  // R32F, `levels` mips
    uint32_t levels = 0;
    uint32_t width = 0, height = 0;  // level 0 (padded)
};
inline constexpr uint32_t kMaxDepthPyramidLevels = 12;
uint32_t paddedPyramidSize(uint32_t n, uint32_t levels);
DepthPyramid addDepthPyramid(PostContext& pc, uint32_t levels, const std::string& name);

}  // namespace afterglow::post
