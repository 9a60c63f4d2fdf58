// Depth of field, gather variant (post/dof.h): a 3×3 tent over both layers with a step of half
// the gather's ring spacing (at most a texel), which closes the gaps between its taps that a
// small bright source would otherwise show as a ring of dots. Premultiplied: energy is kept.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> farIn;
BIND(1) Texture2D<float4> nearIn;
BIND(2) Texture2D<float4> tileTex;
BIND(3) SamplerState linearClamp;
BIND(4) RWTexture2D<float4> outFar;
BIND(5) RWTexture2D<float4> outNear;

#include "post/dof_common.hlsli"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    uint2 tile = min(uint2(float2(id.xy) / pc.resolution) / DOF_TILE, pc.tiles - 1u);
    float R = pc.resolution * tileTex.Load(int3(tile, 0)).r;
    float step = min(0.5 * R / (float(pc.rings) + 0.5), 1.0);
    if (R < 0.5 || step < 0.05) {
        outFar[id.xy] = farIn.Load(int3(id.xy, 0));
        outNear[id.xy] = nearIn.Load(int3(id.xy, 0));
        return;
    }
    float4 far = 0.0, near = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            float w = (2.0 - abs(float(dx))) * (2.0 - abs(float(dy))) / 16.0;
            float2 uv = (float2(id.xy) + 0.5 + step * float2(dx, dy)) / float2(pc.outSize);
            far += w * farIn.SampleLevel(linearClamp, uv, 0.0);
            near += w * nearIn.SampleLevel(linearClamp, uv, 0.0);
        }
    outFar[id.xy] = far;
    outNear[id.xy] = near;
}
