#include "post/motion_blur.h"

#include <algorithm>
#include <cmath>

#include "post/motion_blur_push.hlsli"

namespace afterglow::post {

namespace {

using shader::MotionBlurPush;

constexpr VkFormat kColorFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kTileFormat = VK_FORMAT_R16G16_SFLOAT;  // a half-motion in pixels

// This frame's values and the live settings, read when each pass is recorded: moving the shutter
// scale or the radius never rebuilds the graph. (The sample count is read here too; being a whole
// number, it is part of the chain's shape key all the same.)
MotionBlurPush motionBlurPush(const MotionBlurSettings& s, const FrameInputs& f) {
    MotionBlurPush p{};
    p.size = {f.width, f.height};
    // The share of the frame's motion made while the shutter is open (½: the blur spans ± half of
    // it). Without a previous frame the velocity means nothing: no blur.
    const FrameParams& t = f.params;
    float exposure = t.hasPrevious && t.dt > 0.0f ? std::max(f.lens.shutter * s.shutterScale, 0.0f) / t.dt : 0.0f;
    p.toPixels = glm::vec2(float(f.width), float(f.height)) * (0.5f * exposure);
    p.depth = {f.proj[2][2], f.proj[3][2]};
    // Below the bound the tile images were allocated for, the tiles would not fit in them.
    float radius = std::max(s.maxRadius, MotionBlurSettings::kMinRadius);
    p.maxRadius = radius * float(f.height);
    p.tileSize = motionBlurTileSize(radius, f.height);
    p.tiles = {(f.width + p.tileSize - 1) / p.tileSize, (f.height + p.tileSize - 1) / p.tileSize};
    p.samples = uint32_t(std::clamp(s.samples, 4, 64));
    p.frame = t.index;
    return p;
}

const gpu::Pipeline& pipeline(PostContext& pc, const char* file, const char* entry) {
    return pc.pipelines.compute({file, entry, VK_SHADER_STAGE_COMPUTE_BIT, {}}, sizeof(MotionBlurPush));
}

// TileMax (two passes: rows of K pixels, then K rows) and NeighborMax. The images are sized for
// the smallest tiles max_radius allows; the passes use ceil(size / K) of their texels.
graph::ResourceId addNeighbourMax(PostContext& pc, const PushFn& push) {
    const uint32_t w = pc.frame.width, h = pc.frame.height;
    const uint32_t k = motionBlurTileSize(MotionBlurSettings::kMinRadius, h);
    const uint32_t tw = (w + k - 1) / k, th = (h + k - 1) / k;
    const char* file = "post/motion_blur_tiles.hlsl";
    graph::ResourceId rows = addFullscreenPass(pc, "motion_blur.tile_rows", pipeline(pc, file, "tileRows"), {pc.frame.velocity},
                                               "motion_blur.tile_rows", tw, h, kTileFormat, push);
    graph::ResourceId tiles = addFullscreenPass(pc, "motion_blur.tile_max", pipeline(pc, file, "tileMax"), {rows}, "motion_blur.tile_max",
                                                tw, th, kTileFormat, push);
    return addFullscreenPass(pc, "motion_blur.neighbour_max", pipeline(pc, file, "neighbourMax"), {tiles}, "motion_blur.neighbour_max", tw,
                             th, kTileFormat, push);
}

}  // namespace

uint32_t motionBlurTileSize(float maxRadius, uint32_t height) { return std::max(1u, uint32_t(std::ceil(maxRadius * float(height)))); }

graph::ResourceId addMotionBlur(PostContext& pc, graph::ResourceId hdr, const MotionBlurSettings& s) {
    const FrameInputs& f = pc.frame;
    const bool reconstruction = s.variant == MotionBlurVariant::reconstruction;
    if (f.velocity < 0 || (reconstruction && f.depth < 0)) return hdr;  // no motion (or depth) to blur by
    const MotionBlurSettings* sp = &s;
    const FrameInputs* fp = &pc.frame;
    PushFn push = pushWhenRecorded([sp, fp] { return motionBlurPush(*sp, *fp); });
    if (!reconstruction)
        return addFullscreenPass(pc, "motion_blur.simple", pipeline(pc, "post/motion_blur_simple.hlsl", "main"), {hdr, f.velocity},
                                 "motion_blur.hdr", f.width, f.height, kColorFormat, push);
    graph::ResourceId neighbours = addNeighbourMax(pc, push);
    return addFullscreenPass(pc, "motion_blur.reconstruct", pipeline(pc, "post/motion_blur_reconstruct.hlsl", "main"),
                             {hdr, f.depth, f.velocity, neighbours}, "motion_blur.hdr", f.width, f.height, kColorFormat, push);
}

Effect motionBlurEffect() {
    return makeEffect<MotionBlurSettings>(
        "motion_blur", Stage::Hdr,
        "blur along each pixel's motion while the shutter is open: simple (per-pixel gather) or reconstruction (McGuire et al. 2012)",
        "variant", addMotionBlur);
}

}  // namespace afterglow::post
