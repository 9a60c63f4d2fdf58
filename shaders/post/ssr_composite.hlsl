// Blends the reflection into the HDR image by the material's reflectivity: a mirror-like
// reflectivity of 1 shows the reflection alone.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) Texture2D<float4> reflection;
BIND(2) Texture2D<float4> materialTex;
BIND(3) SamplerState linearClamp;
BIND(4) RWTexture2D<float4> output;

#include "post/ssr_composite_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SsrCompositePush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float3 c = hdr.Load(int3(id.xy, 0)).rgb;
    float4 r = reflection.Load(int3(id.xy, 0));
    float k = materialTex.Load(int3(id.xy, 0)).b * pc.strength;
    output[id.xy] = float4(k > 0.0 ? lerp(c, r.rgb, k) : c, 1.0);
}
