// Mip pyramids (post/pyramid.h), the depth and the colour pyramid built in one pass: each dispatch
// writes up to four levels of one of them, the first from the level before (or the source) and
// the rest from groupshared memory, so that eight levels of two pyramids take four dispatches and
// one barrier instead of sixteen and fourteen (on the H200 at 1080p those cost 0.11 ms, mostly
// the barriers).
// depth: the closest depth (reversed Z: the maximum) of each cell, for hierarchical ray marching
// (Uludag 2014, GPU Pro 5). Level 0 is padded to a multiple of 2^(levels-1) with 0 (the far
// plane), so a cell of level i covers exactly 2^i × 2^i pixels and no pixel is dropped.
// color: the mean of each 2×2, for a cone trace's blurred reads. Sizes halve with truncation, so
// 2x+1 stays inside the level before; an odd edge drops its last texel, and a level one texel
// across averages its one texel with itself.
// Defines: DEPTH_LEVELS or COLOR_LEVELS (1-4: the levels this dispatch writes) and FIRST
// (1: the dispatch of level 0, which reads the sources).
#include "common/frame.hlsli"

#ifndef DEPTH_LEVELS
#define DEPTH_LEVELS 0
#endif
#ifndef COLOR_LEVELS
#define COLOR_LEVELS 0
#endif
#ifndef FIRST
#define FIRST 0
#endif

// Depth at 0-5: its source, the level before this dispatch's first (a one-mip view in the
// general layout) and the four levels written; colour at 6-11 the same. A module builds one kind
// (post/pyramid.cpp says why).
BIND(0) Texture2D<float> depthSource;
BIND(1) Texture2D<float> depthPrev;
BIND(2) RWTexture2D<float> depthDst0;
BIND(3) RWTexture2D<float> depthDst1;
BIND(4) RWTexture2D<float> depthDst2;
BIND(5) RWTexture2D<float> depthDst3;
BIND(6) Texture2D<float4> colorSource;
BIND(7) Texture2D<float4> colorPrev;
BIND(8) RWTexture2D<float4> colorDst0;
BIND(9) RWTexture2D<float4> colorDst1;
BIND(10) RWTexture2D<float4> colorDst2;
BIND(11) RWTexture2D<float4> colorDst3;

#include "post/pyramid_push.hlsli"
[[vk::push_constant]] ConstantBuffer<PyramidPush> pc;

static const uint kGroup = 8;
groupshared float sharedDepth[kGroup * kGroup];
groupshared float4 sharedColor[kGroup * kGroup];

uint2 levelSize(uint2 size0, uint level) { return max(size0 >> level, uint2(1, 1)); }

// This thread's texel of the dispatch's first level.
float firstDepth(uint2 p) {
#if FIRST
    return all(p < pc.depthSourceSize) ? depthSource.Load(int3(p, 0)) : 0.0;
#else
    uint2 s = p * 2;
    return max(max(depthPrev.Load(int3(s, 0)), depthPrev.Load(int3(s + uint2(1, 0), 0))),
               max(depthPrev.Load(int3(s + uint2(0, 1), 0)), depthPrev.Load(int3(s + uint2(1, 1), 0))));
#endif
}
float4 firstColor(uint2 p) {
#if FIRST
    return colorSource.Load(int3(min(p, pc.colorSize0 - 1), 0));
#else
    // The level before, clamped: a level one texel across averages that texel with itself.
    uint2 last = levelSize(pc.colorSize0, pc.level - 1) - 1, s = p * 2, t = min(s + 1, last);
    s = min(s, last);
    return 0.25 * (colorPrev.Load(int3(s, 0)) + colorPrev.Load(int3(uint2(t.x, s.y), 0)) + colorPrev.Load(int3(uint2(s.x, t.y), 0)) +
                   colorPrev.Load(int3(t, 0)));
#endif
}

void writeDepth(uint j, uint2 p, float v) {
    if (any(p >= levelSize(pc.depthSize0, pc.level + j))) return;
    if (j == 0) depthDst0[p] = v;
#if DEPTH_LEVELS > 1
    if (j == 1) depthDst1[p] = v;
#endif
#if DEPTH_LEVELS > 2
    if (j == 2) depthDst2[p] = v;
#endif
#if DEPTH_LEVELS > 3
    if (j == 3) depthDst3[p] = v;
#endif
}
void writeColor(uint j, uint2 p, float4 v) {
    if (any(p >= levelSize(pc.colorSize0, pc.level + j))) return;
    if (j == 0) colorDst0[p] = v;
#if COLOR_LEVELS > 1
    if (j == 1) colorDst1[p] = v;
#endif
#if COLOR_LEVELS > 2
    if (j == 2) colorDst2[p] = v;
#endif
#if COLOR_LEVELS > 3
    if (j == 3) colorDst3[p] = v;
#endif
}

[numthreads(8, 8, 1)]
void reduce(uint3 id : SV_DispatchThreadID, uint3 local : SV_GroupThreadID, uint3 group : SV_GroupID) {
    uint2 t = local.xy;
#if DEPTH_LEVELS > 0
    float d = firstDepth(id.xy);
    writeDepth(0, id.xy, d);
    sharedDepth[t.y * kGroup + t.x] = d;
#endif
#if COLOR_LEVELS > 0
    float4 c = firstColor(id.xy);
    writeColor(0, id.xy, c);
    sharedColor[t.y * kGroup + t.x] = c;
#endif
    // Level j from the 2×2 of level j - 1 in groupshared memory, by the threads of the group's
    // (8 >> j)² texels of it.
    [unroll] for (uint j = 1; j < 4; ++j) {
        GroupMemoryBarrierWithGroupSync();
        uint n = kGroup >> j;
        bool active = all(t < n);
        uint2 s = t * 2, p = group.xy * n + t;
#if DEPTH_LEVELS > 1
        if (active && j < DEPTH_LEVELS)
            d = max(max(sharedDepth[s.y * kGroup + s.x], sharedDepth[s.y * kGroup + s.x + 1]),
                    max(sharedDepth[(s.y + 1) * kGroup + s.x], sharedDepth[(s.y + 1) * kGroup + s.x + 1]));
#endif
#if COLOR_LEVELS > 1
        // The level before's last texel stands in for one past it, as firstColor's clamp.
        uint2 last = levelSize(pc.colorSize0, pc.level + j - 1) - 1 - group.xy * (n * 2), u = min(s + 1, last);
        if (active && j < COLOR_LEVELS)
            c = 0.25 * (sharedColor[s.y * kGroup + s.x] + sharedColor[s.y * kGroup + u.x] + sharedColor[u.y * kGroup + s.x] +
                        sharedColor[u.y * kGroup + u.x]);
#endif
        GroupMemoryBarrierWithGroupSync();
        if (!active) continue;
#if DEPTH_LEVELS > 1
        if (j < DEPTH_LEVELS) {
            writeDepth(j, p, d);
            sharedDepth[t.y * kGroup + t.x] = d;
        }
#endif
#if COLOR_LEVELS > 1
        if (j < COLOR_LEVELS) {
            writeColor(j, p, c);
            sharedColor[t.y * kGroup + t.x] = c;
        }
#endif
    }
}
