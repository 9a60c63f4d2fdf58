// Mip pyramids, one dispatch per level (post/pyramid.h).
// depth: the closest depth (reversed Z: the maximum) of each cell, for hierarchical ray marching
// (Uludag 2014, GPU Pro 5). Level 0 is padded to a multiple of 2^(levels-1) with 0 (the far
// plane), so a cell of level i covers exactly 2^i × 2^i pixels and no pixel is dropped.
// color: the mean of each 2×2, for a cone trace's blurred reads. Sizes halve with truncation, so
// 2x+1 stays inside the level before; an odd edge drops its last texel.
#include "common/frame.hlsli"

// Each pyramid's bindings: its source (level 0 reads it), the previous level (a one-mip view, in
// the general layout) and the level written; depth at 0-2, colour at 3-5 (their formats differ).
BIND(0) Texture2D<float> depthSource;
BIND(1) Texture2D<float> depthSrc;
BIND(2) RWTexture2D<float> depthDst;
BIND(3) Texture2D<float4> colorSource;
BIND(4) Texture2D<float4> colorSrc;
BIND(5) RWTexture2D<float4> colorDst;

#include "post/pyramid_push.hlsli"
[[vk::push_constant]] ConstantBuffer<PyramidPush> pc;

[numthreads(8, 8, 1)]
void depthLevel0(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    depthDst[id.xy] = all(id.xy < pc.srcSize) ? depthSource.Load(int3(id.xy, 0)) : 0.0;
}

[numthreads(8, 8, 1)]
void depthDown(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    uint2 s = id.xy * 2;
    float a = depthSrc.Load(int3(s, 0)), b = depthSrc.Load(int3(s + uint2(1, 0), 0));
    float c = depthSrc.Load(int3(s + uint2(0, 1), 0)), d = depthSrc.Load(int3(s + uint2(1, 1), 0));
    depthDst[id.xy] = max(max(a, b), max(c, d));
}

[numthreads(8, 8, 1)]
void colorLevel0(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    colorDst[id.xy] = colorSource.Load(int3(id.xy, 0));
}

[numthreads(8, 8, 1)]
void colorDown(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.dstSize)) return;
    int2 s = int2(id.xy) * 2;
    colorDst[id.xy] = 0.25 * (colorSrc.Load(int3(s, 0)) + colorSrc.Load(int3(s + int2(1, 0), 0)) + colorSrc.Load(int3(s + int2(0, 1), 0)) +
                              colorSrc.Load(int3(s + int2(1, 1), 0)));
}
