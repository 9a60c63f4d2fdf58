// Depth of field, gather variant (post/dof.h): per DOF_TILE×DOF_TILE tile the largest circle of
// confusion's radius (x) and the nearest pixel's signed radius (y). `dilate` gives each tile the
// radius its pixels must gather over: its own largest (a far pixel gathers within its own circle)
// or the largest near circle of the tiles around it that can reach it (the near field spreads
// over what is behind it).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> input;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> output;

#include "post/dof_common.hlsli"

[numthreads(8, 8, 1)]
void tiles(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.tiles)) return;
    uint2 lo = id.xy * DOF_TILE, hi = min(lo + DOF_TILE, pc.size);
    float largest = 0.0, nearest = 1e9;
    for (uint y = lo.y; y < hi.y; ++y)
        for (uint x = lo.x; x < hi.x; ++x) {
            float r = input.Load(int3(x, y, 0)).r;
            largest = max(largest, abs(r));
            nearest = min(nearest, r);
        }
    output[id.xy] = float4(largest, nearest, 0.0, 0.0);
}

[numthreads(8, 8, 1)]
void dilate(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.tiles)) return;
    float2 own = input.Load(int3(id.xy, 0)).rg;
    float largest = own.x, nearest = 1e9;
    for (int dy = -pc.dilation; dy <= pc.dilation; ++dy)
        for (int dx = -pc.dilation; dx <= pc.dilation; ++dx) {
            int2 t = int2(id.xy) + int2(dx, dy);
            if (any(t < 0) || any(t >= int2(pc.tiles))) continue;
            float2 v = input.Load(int3(t, 0)).rg;
            largest = max(largest, -v.y);
            nearest = min(nearest, v.y);
        }
    output[id.xy] = float4(largest, nearest, 0.0, 0.0);
}
