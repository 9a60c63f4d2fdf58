// Lateral chromatic aberration (post/chromatic_aberration.h). Spectral sample t in [0, 1] (red to
// blue) is magnified about the centre so that at the corners t = 0 and t = 1 lie `amount` pixels
// apart; each sample's colour is a hat function of t per channel, normalised per channel over the
// samples, so a grey image stays grey and 3 samples are exactly one per channel.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> output;

#include "post/chromatic_aberration_push.hlsli"
[[vk::push_constant]] ConstantBuffer<ChromaticAberrationPush> pc;

float3 spectrum(float t) { return max(float3(1.0 - 2.0 * t, 1.0 - abs(2.0 * t - 1.0), 2.0 * t - 1.0), 0.0); }

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 size = float2(pc.size);
    float2 uv = (float2(id.xy) + 0.5) / size;
    // Pixels from the centre, and the magnification per unit t: the corner (half the diagonal)
    // moves by `amount` pixels from t = 0 to t = 1.
    float2 fromCentre = (uv - 0.5) * size;
    float perT = pc.amount / (0.5 * length(size));
    float3 sum = 0.0, weight = 0.0;
    for (uint k = 0; k < pc.samples; ++k) {
        float t = float(k) / float(pc.samples - 1);
        float2 at = (0.5 * size + fromCentre * (1.0 - (t - 0.5) * perT)) / size;  // blue's image outward
        float3 w = spectrum(t);
        sum += w * hdr.SampleLevel(linearClamp, at, 0.0).rgb;
        weight += w;
    }
    float4 c = hdr.Load(int3(id.xy, 0));
    output[id.xy] = float4(sum / max(weight, 1e-6), c.a);
}
