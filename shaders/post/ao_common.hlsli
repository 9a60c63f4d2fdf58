// What the ambient-occlusion passes share: positions from linear depth, the noise pattern and
// the final mapping of visibility to what lighting reads.
#ifndef AFTERGLOW_POST_AO_COMMON_HLSLI
#define AFTERGLOW_POST_AO_COMMON_HLSLI
#include "common/frame.hlsli"
#include "post/ao_push.hlsli"

// The G-buffer pixel an AO texel stands for: at half resolution the top-left of its 2×2, so its
// position is that pixel's exactly (the upsample weighs by the same positions).
float2 aoUv(int2 q, float scale, uint2 fullSize) { return (float2(q) * scale + 0.5) / float2(fullSize); }

// View-space position at uv of a point `z` view units in front of the camera.
float3 viewAt(float4 proj, float2 uv, float z) {
    float2 ndc = uv * 2.0 - 1.0;
    return float3(ndc.x * z / proj.x, ndc.y * z / proj.y, -z);
}

// Reversed-Z depth -> view units in front of the camera (0 for the sky, depth 0).
float linearDepth(float4 proj, float d) { return d > 0.0 ? proj.w / (d + proj.z) : 0.0; }

// ao.depth (reversed Z) at AO texel q, in view units.
float depthAt(Texture2D<float> t, float4 proj, int2 q) { return linearDepth(proj, t.Load(int3(q, 0))); }

// ao.depth between texels: at continuous texel coordinates x (centres at whole numbers),
// interpolated in reversed Z, which is linear in screen space on a plane, so that a sample on a
// plane lies on it exactly (rounding to a texel centre would put it off the line searched, and a
// plane seen obliquely would seem to occlude itself). Across an edge it gives a point between the
// surfaces; toward the sky (depth 0) one farther away, which occludes nothing.
float depthBetween(Texture2D<float> t, SamplerState s, float4 proj, float2 x, uint2 size) {
    return linearDepth(proj, t.SampleLevel(s, (x + 0.5) / float2(size), 0.0));
}

// Two values in [0, 1) per pixel: a 4×4 Bayer pattern (and a shifted copy) so that every 4×4
// tile holds each phase once and the blur's 5-tap [1 2 2 2 1] kernel averages them equally;
// moved along the R2 sequence (Roberts 2018) per frame when frames are accumulated.
static const uint kBayer4[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
float2 aoNoise(int2 q, uint frame) {
    uint2 a = uint2(q) & 3u, b = (uint2(q) + uint2(2, 1)) & 3u;
    float2 n = (float2(kBayer4[a.y * 4 + a.x], kBayer4[b.x * 4 + b.y]) + 0.5) / 16.0;
    return frac(n + float(frame) * float2(0.7548776662, 0.5698402910));
}

// The visibility shaped by the settings, and what lighting reads: R for diffuse ambient, G what
// the IBL specular's occlusion derives from (common/brdf.hlsli, specularOcclusion): the
// visibility, or 1 when that is off.
float4 finalVisibility(float v, float intensity, float power, uint flags) {
    v = lerp(1.0, pow(saturate(v), power), intensity);
    return float4(v, (flags & AO_SPECULAR_OCCLUSION) != 0 ? v : 1.0, 0.0, 0.0);
}

#endif
