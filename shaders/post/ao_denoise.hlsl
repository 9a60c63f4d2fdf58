// Ambient occlusion's blur: 5×5 taps weighted [1 2 2 2 1] in x and y (each phase of the 4×4
// noise pattern then counts equally on a flat surface), each tap also by how near it lies to the
// pixel's tangent plane and how alike its normal is, so that occlusion does not cross edges.
// FINAL: the last pass at full resolution, writing what lighting reads (ao_common.hlsli).
#include "post/ao_common.hlsli"

#ifndef BLUR
#define BLUR 1
#endif
#ifndef FINAL
#define FINAL 0
#endif
#ifndef HAS_PREVIOUS
#define HAS_PREVIOUS 0
#endif

BIND(0) Texture2D<float4> source;
BIND(1) Texture2D<float> aoDepth;
BIND(2) Texture2D<float2> aoNormal;
#if HAS_PREVIOUS
BIND(3) Texture2D<float4> previous;  // the scene input before this one: multiplied in
BIND(5) RWTexture2D<float4> outAo;
#else
BIND(4) RWTexture2D<float4> outAo;  // (after the pass's sampler, unused)
#endif
[[vk::push_constant]] ConstantBuffer<AoPush> pc;

float3 positionAt(int2 q, float z) { return viewAt(pc.proj, aoUv(q, pc.scale, pc.fullSize), z); }

float blurred(int2 q, float z) {
    float3 P = positionAt(q, z), N = decodeNormal(aoNormal.Load(int3(q, 0)));
    static const float k[5] = {1.0, 2.0, 2.0, 2.0, 1.0};
    float sum = 0.0, wsum = 0.0;
    for (int y = -2; y <= 2; ++y)
        for (int x = -2; x <= 2; ++x) {
            int2 t = clamp(q + int2(x, y), int2(0, 0), int2(pc.aoSize) - 1);
            float zt = depthAt(aoDepth, pc.proj, t);
            if (zt <= 0.0) continue;
            float plane = abs(dot(N, positionAt(t, zt) - P)) / (0.02 * z);
            float w = k[x + 2] * k[y + 2] * saturate(1.0 - plane) * pow(saturate(dot(N, decodeNormal(aoNormal.Load(int3(t, 0))))), 8.0);
            sum += source.Load(int3(t, 0)).r * w;
            wsum += w;
        }
    return wsum > 0.0 ? sum / wsum : source.Load(int3(q, 0)).r;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.aoSize)) return;
    int2 q = int2(id.xy);
    float z = depthAt(aoDepth, pc.proj, q);
    float v = z > 0.0 ? (BLUR ? blurred(q, z) : source.Load(int3(q, 0)).r) : 1.0;
#if FINAL
    float4 o = finalVisibility(v, pc.intensity, pc.power, pc.flags);
#if HAS_PREVIOUS
    o.rg *= previous.Load(int3(q, 0)).rg;
#endif
    outAo[id.xy] = o;
#else
    outAo[id.xy] = float4(v, 0.0, 0.0, 0.0);
#endif
}
