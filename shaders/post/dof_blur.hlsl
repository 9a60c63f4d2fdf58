// Depth of field, gaussian variant (post/dof.h): one axis of the separable blur of both layers.
// Each source pixel spreads by a normalised Gaussian of σ = r/2 (r its own circle of confusion's
// radius: the second moment of a disk of radius r), truncated at 1.5·r; gathered here, so a pixel
// receives what its neighbours' circles reach it with. AXIS 0 (horizontal) reads the image and
// splits it into the far and near layers by each pixel's circle of confusion; AXIS 1 (vertical)
// reads those layers (premultiplied colour, coverage) and the same circles of confusion.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> farIn;   // AXIS 0: the HDR image
BIND(1) Texture2D<float4> nearIn;  // AXIS 0: the HDR image again
BIND(2) Texture2D<float4> cocTex;
BIND(3) SamplerState linearClamp;
BIND(4) RWTexture2D<float4> outFar;
BIND(5) RWTexture2D<float4> outNear;

#include "post/dof_common.hlsli"

#ifndef AXIS
#define AXIS 0
#endif

// The weight at offset i of a Gaussian scattered from a pixel of radius r, normalised over its
// taps (the sum of exp(-i²/2σ²) is close to √(2π)·σ, and 1 below a pixel).
float scatterWeight(float i, float r) {
    float sigma = 0.5 * max(r, 0.5);
    if (abs(i) > 1.5 * r + 0.5) return 0.0;
    return exp(-i * i / (2.0 * sigma * sigma)) / max(1.0, 2.5066283 * sigma);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    const int2 axis = AXIS == 0 ? int2(1, 0) : int2(0, 1);
    const int reach = int(ceil(1.5 * pc.lens.z + 0.5));
    float4 far = 0.0, near = 0.0;
    for (int i = -reach; i <= reach; ++i) {
        int2 q = clamp(int2(id.xy) + axis * i, int2(0, 0), int2(pc.size) - 1);
        float r = cocTex.Load(int3(q, 0)).r;
        float w = scatterWeight(float(i), abs(r));
        if (w == 0.0) continue;
#if AXIS == 0
        float4 c = float4(farIn.Load(int3(q, 0)).rgb, 1.0);
        far += w * farWeight(r) * c;
        near += w * nearWeight(r) * c;
#else
        far += w * farIn.Load(int3(q, 0));
        near += w * nearIn.Load(int3(q, 0));
#endif
    }
    outFar[id.xy] = far;
    outNear[id.xy] = near;
}
