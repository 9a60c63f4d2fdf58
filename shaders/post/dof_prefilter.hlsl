// Depth of field, gather variant (post/dof.h): the image at the gather's resolution with one
// circle of confusion per texel. At half resolution, of each 2×2 block the nearest pixel's circle
// is kept (a near edge keeps its reach) and the colour is the mean of the pixels within a pixel of
// it, so a far pixel's colour does not ride on a near texel; at full resolution, each pixel.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) Texture2D<float4> cocTex;
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> output;  // rgb, a: circle of confusion (full-resolution pixels)

#include "post/dof_common.hlsli"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    const int f = pc.resolution < 1.0 ? 2 : 1;
    int2 base = int2(id.xy) * f;
    float r[4];
    float3 c[4];
    float nearest = 1e9;
    for (int k = 0; k < f * f; ++k) {
        int2 q = min(base + int2(k % f, k / f), int2(pc.size) - 1);
        r[k] = cocTex.Load(int3(q, 0)).r;
        c[k] = hdr.Load(int3(q, 0)).rgb;
        nearest = min(nearest, r[k]);
    }
    float3 sum = 0.0;
    float n = 0.0;
    for (int j = 0; j < f * f; ++j)
        if (r[j] - nearest < 1.0) {
            sum += c[j];
            n += 1.0;
        }
    output[id.xy] = float4(sum / n, nearest);
}
