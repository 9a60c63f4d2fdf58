// The fused pass of consecutive per-pixel effects (post/pointwise.h): one read and one write of
// the image for all of them. The chain's prelude includes post/pointwise_common.hlsli and each
// step's file, then defines POINTWISE_STEPS(c, p) as the steps' calls in chain order.
#ifndef POINTWISE_STEPS
#include "post/pointwise_common.hlsli"
#define POINTWISE_STEPS(c, p)  // compiled alone (shader checks): no steps, a copy
#endif

BIND(0) Texture2D<float4> src;
BIND(1) RWTexture2D<float4> dst;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    Pixel p;
    p.xy = id.xy;
    p.uv = (float2(id.xy) + 0.5) / float2(pc.size);
    p.size = pc.size;
    p.frame = pc.frame;
    float4 c = src.Load(int3(id.xy, 0));
    float3 rgb = c.rgb;
    POINTWISE_STEPS(rgb, p)
    dst[id.xy] = float4(rgb, c.a);
}
