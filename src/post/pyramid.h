#pragma once
// Mip pyramids of a frame's images, built together in one pass (shaders/post/pyramid.hlsl: each
// dispatch writes four levels of one of them, three from groupshared memory): the closest-depth
// pyramid a hierarchical (Hi-Z) screen-space march skips empty space with, and the mean-colour
// pyramid a cone trace reads blurred light from.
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

// The mean colour of an image: level 0 the image, each level the mean of 2×2 of the one before
// (sizes halve with truncation; an odd edge drops its last texel). RGBA16F, `levels` mips.
struct ColorPyramid {
    graph::ResourceId image = -1;
    uint32_t levels = 0;
};
// The levels a colour pyramid of a w × h image has, at most `most`.
uint32_t colorPyramidLevels(uint32_t w, uint32_t h, uint32_t most);

struct Pyramids {
    DepthPyramid depth;  // of the frame's depth; none (image -1) for 0 levels
    ColorPyramid color;  // of `colorSource`; none for 0 levels
};
// One pass named `name` writing images `name`.depth and `name`.color.
Pyramids addPyramids(PostContext& pc, uint32_t depthLevels, graph::ResourceId colorSource, uint32_t colorLevels, const std::string& name);

}  // namespace afterglow::post
