// SMAA, pass 3 of 3: neighbourhood blending (Jimenez et al. 2012, "SMAA: Enhanced Subpixel
// Morphological Antialiasing", section 3.5). Each pixel has four edges, and pass 2 stored the
// weight of each on one side of it: its top and left edges in its own entry (R, B), its bottom
// and right edges in its neighbours' (the pixel below's G, the right one's A). The stronger
// direction wins (horizontal or vertical edges) and the pixel mixes with its neighbours across
// those edges by their weights, in one bilinear fetch per side placed at the weight's distance.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> ldr;
BIND(1) Texture2D<float4> blendWeights;
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> output;

#include "post/smaa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SmaaBlendPush> pc;

float4 weightsOf(int2 p) { return blendWeights.Load(int3(clamp(p, int2(0, 0), int2(pc.size) - 1), 0)); }

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 p = int2(id.xy);
    float2 texel = 1.0 / float2(pc.size);
    float2 uv = (float2(id.xy) + 0.5) * texel;
    float4 own = weightsOf(p);
    // Toward the right, the bottom, the left and the top neighbour.
    float4 a = float4(weightsOf(p + int2(1, 0)).a, weightsOf(p + int2(0, 1)).g, own.b, own.r);
    if (dot(a, float4(1.0, 1.0, 1.0, 1.0)) < 1e-5) { output[id.xy] = float4(ldr.Load(int3(p, 0)).rgb, 1.0); return; }

    bool horizontal = max(a.x, a.z) > max(a.y, a.w);  // mixing with the left/right neighbours
    float2 forward = horizontal ? float2(a.x, 0.0) : float2(0.0, a.y);   // toward +x or +y
    float2 backward = horizontal ? float2(a.z, 0.0) : float2(0.0, a.w);  // toward -x or -y
    float2 w = horizontal ? a.xz : a.yw;
    w /= w.x + w.y;
    // Bilinear reads a weight's distance away: each mixes the pixel with one neighbour.
    float3 ahead = ldr.SampleLevel(linearClamp, uv + forward * texel, 0).rgb;
    float3 behind = ldr.SampleLevel(linearClamp, uv - backward * texel, 0).rgb;
    output[id.xy] = float4(w.x * ahead + w.y * behind, 1.0);
}
