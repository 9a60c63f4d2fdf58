// Ambient occlusion, step 1: the G-buffer's reversed-Z depth (R32F, 0 = sky; kept so, since it
// is linear in screen space on a plane and the searches interpolate it) and its normal
// (octahedral RG16F) at the AO's resolution; at half resolution each texel takes the top-left
// pixel of its 2×2 (aoUv names that pixel's position).
#include "post/ao_common.hlsli"
#include "post/ao_gbuffer.hlsli"

BIND(2) RWTexture2D<float4> outDepth;
BIND(3) RWTexture2D<float4> outNormal;
[[vk::push_constant]] ConstantBuffer<AoPush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.aoSize)) return;
    int2 p = int2(float2(id.xy) * pc.scale);
    outDepth[id.xy] = float4(gbufferDepth(p), 0.0, 0.0, 0.0);
    outNormal[id.xy] = float4(encodeNormal(gbufferNormal(p)), 0.0, 0.0);
}
