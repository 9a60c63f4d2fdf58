// Sharpening after the TAA resolve: an unsharp mask over the four neighbours, in the tone-mapped
// space TAA blends in (so a bright neighbour cannot ring the pixel negative).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> source;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> output;

#include "post/taa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<TaaSharpenPush> pc;

float3 at(int2 p) { return toWeighted(max(source.Load(int3(clamp(p, int2(0, 0), int2(pc.size) - 1), 0)).rgb, 0.0)); }

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 p = int2(id.xy);
    float3 c = at(p);
    float3 around = (at(p + int2(1, 0)) + at(p - int2(1, 0)) + at(p + int2(0, 1)) + at(p - int2(0, 1))) * 0.25;
    float3 s = clamp(c + (c - around) * (2.0 * pc.sharpness), 0.0, 0.999);
    output[id.xy] = float4(fromWeighted(s), 1.0);
}
