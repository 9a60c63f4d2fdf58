// Ambient occlusion from half resolution to the G-buffer's: each pixel takes the four half-res
// texels around it, weighted bilinearly and by how near each texel's point lies to the pixel's
// tangent plane, so that a silhouette's occlusion stays on its side; with none near, the
// nearest-depth texel. Writes what lighting reads (ao_common.hlsli).
#include "post/ao_common.hlsli"
#include "post/ao_gbuffer.hlsli"

#ifndef HAS_PREVIOUS
#define HAS_PREVIOUS 0
#endif

BIND(2) Texture2D<float4> source;  // visibility at half resolution
BIND(3) Texture2D<float> aoDepth;  // half resolution, reversed Z
#if HAS_PREVIOUS
BIND(4) Texture2D<float4> previous;  // the scene input before this one: multiplied in
BIND(6) RWTexture2D<float4> outAo;
#else
BIND(5) RWTexture2D<float4> outAo;  // (after the pass's sampler, unused)
#endif
[[vk::push_constant]] ConstantBuffer<AoPush> pc;

float upsampled(int2 p, float z) {
    float3 P = viewAt(pc.proj, (float2(p) + 0.5) / float2(pc.fullSize), z), N = gbufferNormal(p);
    // Texel i stands for pixel scale·i: pixel p lies f of the way from texel i0 to i0 + 1.
    float2 at = float2(p) / pc.scale;
    int2 i0 = int2(floor(at));
    float2 f = at - float2(i0);
    float sum = 0.0, wsum = 0.0, nearest = 1.0, best = 1e30;
    for (int k = 0; k < 4; ++k) {
        int2 o = int2(k & 1, k >> 1);
        int2 t = min(i0 + o, int2(pc.aoSize) - 1);
        float zt = depthAt(aoDepth, pc.proj, t);
        if (zt <= 0.0) continue;
        float v = source.Load(int3(t, 0)).r;
        float plane = abs(dot(N, viewAt(pc.proj, aoUv(t, pc.scale, pc.fullSize), zt) - P)) / (0.01 * z);
        float bil = (o.x ? f.x : 1.0 - f.x) * (o.y ? f.y : 1.0 - f.y);
        float w = bil * saturate(1.0 - plane);
        sum += v * w;
        wsum += w;
        if (abs(zt - z) < best) best = abs(zt - z), nearest = v;
    }
    return wsum > 1e-3 ? sum / wsum : nearest;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.fullSize)) return;
    int2 p = int2(id.xy);
    float z = linearDepth(pc.proj, gbufferDepth(p));
    float4 o = finalVisibility(z > 0.0 ? upsampled(p, z) : 1.0, pc.intensity, pc.power, pc.flags);
#if HAS_PREVIOUS
    o.rg *= previous.Load(int3(p, 0)).rg;
#endif
    outAo[id.xy] = o;
}
