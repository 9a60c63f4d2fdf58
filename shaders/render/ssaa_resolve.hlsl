// SSAA, the thesis's method: the scene was rendered at k× width and height; filter it down to the
// output size. HDR colour is averaged with weights 1/(1+max(rgb)) (so one bright sample does not
// dominate an edge) and un-weighted; depth / normal / material / velocity take the sample nearest
// the output pixel's centre (velocity in UV units is the same at either size).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hiColor;
BIND(1) Texture2D<float> hiDepth;
BIND(2) Texture2D<float2> hiNormal;
BIND(3) Texture2D<float4> hiMaterial;
BIND(4) RWTexture2D<float4> outColor;
BIND(5) RWTexture2D<float4> outDepth;
BIND(6) RWTexture2D<float4> outNormal;
BIND(7) RWTexture2D<float4> outMaterial;
BIND(8) Texture2D<float2> hiVelocity;
BIND(9) RWTexture2D<float4> outVelocity;
BIND(10) Texture2D<float4> hiSpecular;  // as material, the centre sample
BIND(11) RWTexture2D<float4> outSpecular;

#include "render/ssaa_resolve_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SsaaResolvePush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int k = int(pc.factor);
    int2 base = int2(id.xy) * k;
    float3 sum = 0.0;
    float wsum = 0.0;
    for (int y = 0; y < k; ++y)
        for (int x = 0; x < k; ++x) {
            float3 c = hiColor.Load(int3(base + int2(x, y), 0)).rgb;
            float w = resolveWeight(c);
            sum += c * w;
            wsum += w;
        }
    int2 centre = base + int2(k / 2, k / 2);
    outColor[id.xy] = float4(sum / wsum, 1.0);
    outDepth[id.xy] = float4(hiDepth.Load(int3(centre, 0)), 0, 0, 0);
    outNormal[id.xy] = float4(hiNormal.Load(int3(centre, 0)), 0, 0);
    outMaterial[id.xy] = hiMaterial.Load(int3(centre, 0));
    outVelocity[id.xy] = float4(hiVelocity.Load(int3(centre, 0)), 0, 0);
    outSpecular[id.xy] = hiSpecular.Load(int3(centre, 0));
}
