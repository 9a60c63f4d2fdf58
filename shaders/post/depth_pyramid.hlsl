// The closest-depth pyramid, one dispatch per level (post/depth_pyramid.h): the closest depth
// (reversed Z: the maximum) of each cell, for hierarchical ray marching (Uludag 2014, GPU Pro 5).
// Level 0 is padded to a multiple of 2^(levels-1) with 0 (the far plane), so a cell of level i
// covers exactly 2^i × 2^i pixels and no pixel is dropped.
#include "common/frame.hlsli"

BIND(0) Texture2D<float> depthTex;
BIND(1) Texture2D<float> depthSrc;  // the previous level (a one-mip view, in the general layout)
BIND(2) RWTexture2D<float> depthDst;

#include "post/depth_pyramid_push.hlsli"
[[vk::push_constant]] ConstantBuffer<DepthPyramidPush> pc;

[numthreads(8, 8, 1)]
void depthLevel0(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    depthDst[id.xy] = all(id.xy < pc.srcSize) ? depthTex.Load(int3(id.xy, 0)) : 0.0;
}

[numthreads(8, 8, 1)]
void depthDown(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    uint2 s = id.xy * 2;
    float a = depthSrc.Load(int3(s, 0)), b = depthSrc.Load(int3(s + uint2(1, 0), 0));
    float c = depthSrc.Load(int3(s + uint2(0, 1), 0)), d = depthSrc.Load(int3(s + uint2(1, 1), 0));
    depthDst[id.xy] = max(max(a, b), max(c, d));
}
