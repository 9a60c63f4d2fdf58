// Motion blur's tile passes (post/motion_blur.h; McGuire, Hennessy, Bukowski, Osman 2012, "A
// Reconstruction Filter for Plausible Motion Blur", TileMax and NeighborMax): the longest
// half-motion in each K×K tile, K the maximum radius, then the longest of each tile's 3×3
// neighbourhood, so that every pixel whose blur can reach a pixel lies in a tile its neighbour
// maximum has seen. TileMax runs as two passes (K pixels of a row, then K rows), each thread
// reading K texels instead of K².
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> source;  // tileRows: the velocity (UV); tileMax: tileRows' output; neighbourMax: tileMax's
BIND(1) SamplerState linearClamp;  // unused: addFullscreenPass binds it
BIND(2) RWTexture2D<float4> output;

#include "post/motion_blur_push.hlsli"
[[vk::push_constant]] ConstantBuffer<MotionBlurPush> pc;
#include "post/motion_blur_common.hlsli"

float2 longer(float2 a, float2 b) { return dot(b, b) > dot(a, a) ? b : a; }

// One texel per (tile column, pixel row): the longest half-motion of the row's K pixels.
[numthreads(8, 8, 1)]
void tileRows(uint3 id : SV_DispatchThreadID) {
    if (id.x >= pc.tiles.x || id.y >= pc.size.y) return;
    uint x0 = id.x * pc.tileSize, x1 = min(x0 + pc.tileSize, pc.size.x);
    float2 m = 0.0;
    for (uint x = x0; x < x1; ++x) m = longer(m, halfMotion(source.Load(int3(x, id.y, 0)).xy));
    output[id.xy] = float4(m, 0.0, 0.0);
}

// One texel per tile: the longest of its K rows.
[numthreads(8, 8, 1)]
void tileMax(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.tiles)) return;
    uint y0 = id.y * pc.tileSize, y1 = min(y0 + pc.tileSize, pc.size.y);
    float2 m = 0.0;
    for (uint y = y0; y < y1; ++y) m = longer(m, source.Load(int3(id.x, y, 0)).xy);
    output[id.xy] = float4(m, 0.0, 0.0);
}

// One texel per tile: the longest tile maximum of its 3×3 neighbourhood.
[numthreads(8, 8, 1)]
void neighbourMax(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.tiles)) return;
    float2 m = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int2 t = int2(id.xy) + int2(dx, dy);
            if (all(t >= 0) && all(t < int2(pc.tiles))) m = longer(m, source.Load(int3(t, 0)).xy);
        }
    output[id.xy] = float4(m, 0.0, 0.0);
}
