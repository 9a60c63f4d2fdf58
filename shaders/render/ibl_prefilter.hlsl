// GGX prefilter of the equirectangular environment for one roughness: the first factor of the
// split sum (Karis 2013, "Real Shading in Unreal Engine 4"), with N = V = R, by importance
// sampling the GGX lobe. Each sample reads the mip of the box-filtered chain whose texels are as
// large as the sample's share of the lobe (Křivánek & Colbert 2008, "Real-time Shading with
// Filtered Importance Sampling", with their +1 bias), which keeps the sample count low.
// Writes one mip of the prefiltered chain (roughness = mip / (mips - 1), as lighting reads it).
#include "common/brdf.hlsli"
#include "render/ibl_push.hlsli"

BIND(0) Texture2D<float4> source;  // the map with its box-filtered mips
BIND(1) SamplerState envSampler;   // linear, wrapping in u
BIND(2) RWTexture2D<float4> output;

[[vk::push_constant]] ConstantBuffer<IblPrefilterPush> pc;

// The direction of equirect texture coordinate uv (equirectUV's inverse, rotation 0).
float3 equirectDirection(float2 uv) {
    float phi = (uv.x - 0.5) * 2.0 * PI, theta = uv.y * PI;
    return float3(sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi));
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    if (pc.roughness <= 0.0) {  // a mirror: the map itself (sampled at its own texel centres)
        output[id.xy] = float4(source.SampleLevel(envSampler, uv, 0.0).rgb, 1.0);
        return;
    }
    float3 N = equirectDirection(uv);
    float3 up = abs(N.y) < 0.999 ? float3(0, 1, 0) : float3(1, 0, 0);
    float3 T = normalize(cross(up, N)), B = cross(N, T);
    float a = pc.roughness * pc.roughness;
    float3 sum = 0.0;
    float weight = 0.0;
    for (uint i = 0; i < pc.samples; ++i) {
        float2 xi = float2((float(i) + 0.5) / float(pc.samples), radicalInverse(i));
        float3 h = ggxHalfVector(a, xi);
        float cosH = h.z;
        float3 H = T * h.x + B * h.y + N * h.z;
        float3 L = 2.0 * dot(N, H) * H - N;
        float NoL = dot(N, L);
        if (NoL <= 0.0) continue;
        // pdf of L: D(h)·(n·h) / (4 v·h), and v = n: D / 4. The sample stands for 1/(n·pdf) of the
        // sphere; an equirect texel of mip 0 at L's latitude covers (2π/w)(π/h)·sin θ.
        float pdf = D_GGX(cosH, a) * 0.25;
        float sampleAngle = 1.0 / (float(pc.samples) * pdf + 1e-8);
        float texelAngle = pc.texelAngle * max(sqrt(1.0 - L.y * L.y), 1e-3);
        float lod = clamp(0.5 * log2(sampleAngle / texelAngle) + 1.0, 0.0, pc.mips - 1.0);
        sum += source.SampleLevel(envSampler, equirectUV(L, 0.0), lod).rgb * NoL;
        weight += NoL;
    }
    output[id.xy] = float4(sum / max(weight, 1e-8), 1.0);
}
