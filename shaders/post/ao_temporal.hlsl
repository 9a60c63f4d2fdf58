// Ambient occlusion accumulated over frames (when an effect such as TAA jitters them and the
// noise moves with the frame index): each texel's history is found along the motion vector and
// kept where the surface there was this one (its depth in the previous view matches), blended by
// 1/n up to 1/temporal_frames. Writes the accumulated visibility, this texel's depth and n: the
// next frame's history.
#include "post/ao_common.hlsli"

#ifndef GBUFFER_SAMPLES
#define GBUFFER_SAMPLES 1
#endif
BIND(0) Texture2D<float4> current;
BIND(1) Texture2D<float> aoDepth;
#if GBUFFER_SAMPLES > 1
BIND(2) Texture2DMS<float2> gVelocity;
float2 velocityAt(int2 p) { return gVelocity.Load(p, 0); }
#else
BIND(2) Texture2D<float2> gVelocity;
float2 velocityAt(int2 p) { return gVelocity.Load(int3(p, 0)); }
#endif
BIND(3) Texture2D<float4> history;  // R visibility, G depth (view units), B frames accumulated
BIND(5) RWTexture2D<float4> outAo;  // (4: the pass's sampler, unused)
[[vk::push_constant]] ConstantBuffer<AoTemporalPush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.aoSize)) return;
    int2 q = int2(id.xy);
    float v = current.Load(int3(q, 0)).r, z = depthAt(aoDepth, pc.proj, q);
    float4 result = float4(v, z, 1.0, 0.0);
    if ((pc.flags & AO_HISTORY) != 0 && z > 0.0) {
        float2 uv = aoUv(q, pc.scale, pc.fullSize);
        float2 prevUv = uv - velocityAt(int2(float2(q) * pc.scale));
        int2 hq = int2(floor(prevUv * float2(pc.fullSize) / pc.scale));
        if (all(hq >= 0) && all(hq < int2(pc.aoSize))) {
            float4 h = history.Load(int3(hq, 0));
            // Where this point was in the previous view: its depth there must be the history's.
            float prevZ = -mul(pc.viewToPrevView, float4(viewAt(pc.proj, uv, z), 1.0)).z;
            if (h.b > 0.0 && abs(h.g - prevZ) <= 0.02 * prevZ) {
                float n = h.b + 1.0;
                result.r = lerp(h.r, v, max(1.0 / n, pc.minBlend));
                result.b = min(n, 1.0 / pc.minBlend);
            }
        }
    }
    outAo[id.xy] = result;
}
