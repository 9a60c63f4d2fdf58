// Depth of field (post/dof.h): the sharp image, its far layer blended in by each pixel's own
// circle of confusion, and the near layer over both by its coverage. The layers may be at half
// resolution (gather): sampled bilinearly, premultiplied, so an empty texel adds nothing.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) Texture2D<float4> cocTex;
BIND(2) Texture2D<float4> farLayer;
BIND(3) Texture2D<float4> nearLayer;
BIND(4) SamplerState linearClamp;
BIND(5) RWTexture2D<float4> output;

#include "post/dof_common.hlsli"

// Half-resolution layers spread a pixel by about 1.25 px² more variance than its circle (the
// 2×2 prefilter, taps at whole texels, the bilinear upsample): far too much for a circle of 2 px.
// Mixing in the sharp pixel with weight 1 − t, t = (r²/4) / (r²/4 + 1.25), keeps the second
// moment of a circle of radius r (measured on scenes/camera-effects.json at 320×180:
// docs/effects.md, "Depth of field").
float halfResolutionShare(float r) {
    if ((pc.flags & DOF_HALF_RESOLUTION) == 0u) return 1.0;
    float v = 0.25 * r * r;
    return v / (v + 1.25);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float4 sharp = hdr.Load(int3(id.xy, 0));
    float r = cocTex.Load(int3(id.xy, 0)).r;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float4 far = farLayer.SampleLevel(linearClamp, uv, 0.0);
    float4 near = nearLayer.SampleLevel(linearClamp, uv, 0.0);
    float3 c = far.a > 1e-3 ? lerp(sharp.rgb, normalisedLayer(far), farWeight(r) * halfResolutionShare(r)) : sharp.rgb;
    c = near.rgb / max(near.a, 1.0) + (1.0 - saturate(near.a)) * c;
    output[id.xy] = float4(c, sharp.a);
}
