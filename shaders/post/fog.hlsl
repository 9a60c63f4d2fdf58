// Distance and height fog (post/fog.h). Density ρ(y) = density·exp(-falloff·(y - height)); along
// the ray from the camera (height y0, unit direction with world-y component v) between `start`
// and the surface at distance d, the optical depth is
//   τ = density·exp(-falloff·(y0 - height))·exp(-a·start)·L·(1 - exp(-a·L))/(a·L),
// a = falloff·v, L = d - start (the last factor is 1 as a·L → 0). Output: c·T + fog·(1 - T),
// T = max(exp(-τ), 1 - max opacity).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) Texture2D<float4> depthTex;
BIND(2) Texture2D<float4> envMap;
BIND(3) SamplerState envSampler;
BIND(4) RWTexture2D<float4> output;

#include "post/fog_push.hlsli"
[[vk::push_constant]] ConstantBuffer<FogPush> pc;

// (1 - exp(-x)) / x, stable near 0.
float fogShape(float x) { return abs(x) < 1e-4 ? 1.0 - 0.5 * x : (1.0 - exp(-x)) / x; }

float fogTransmittance(float d, float v) {
    float L = max(d - pc.start, 0.0);
    float a = pc.fog.y * v;
    float tau = pc.fog.x * exp(-pc.fog.y * (pc.invView1.w - pc.fog.z)) * exp(-a * pc.start) * L * fogShape(a * L);
    return max(exp(-tau), pc.fog.w);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float4 c = hdr.Load(int3(id.xy, 0));
    float depth = depthTex.Load(int3(id.xy, 0)).r;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float2 ndc = uv * 2.0 - 1.0;
    // The view ray through the pixel, and the surface's distance along it (the sky: sky distance).
    float3 ray = float3(ndc.x / pc.proj.x, ndc.y / pc.proj.y, -1.0);
    float d;
    if (depth > 0.0) d = length(ray * (pc.proj.w / (depth + pc.proj.z)));
    else if (pc.env.w > 0.0) d = pc.env.w;
    else { output[id.xy] = c; return; }
    float3 dir = normalize(float3(dot(pc.invView0.xyz, ray), dot(pc.invView1.xyz, ray), dot(pc.invView2.xyz, ray)));
    float t = fogTransmittance(d, dir.y);
    float3 fog = pc.color.rgb;
    if (pc.color.w > 0.5) fog = skyRadiance(envMap, envSampler, true, dir, pc.env.x, pc.env.y, 0.0, pc.env.z);
    output[id.xy] = float4(c.rgb * t + fog * (1.0 - t), c.a);
}
