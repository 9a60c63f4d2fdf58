// SMAA, pass 1 of 3: edge detection (Jimenez et al. 2012, "SMAA: Enhanced Subpixel Morphological
// Antialiasing", section 3.1). Each pixel records whether it differs from its left (R) and top
// (G) neighbour by at least the threshold, in luma (COLOR_EDGES 0) or in the largest colour
// channel difference (COLOR_EDGES 1), on display-encoded values (the eye's contrast, not the
// light's). Local contrast adaptation drops an edge where a neighbouring edge — right, bottom,
// or one pixel further left/up — is `localContrast` times stronger: next to a strong edge a
// weak one is not seen, and filtering it would blur the strong one's neighbourhood.
// Every pixel is written, no edge as 0 (the weight pass reads the image with no clear before).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> ldr;
BIND(1) SamplerState linearClamp;  // unused: every read is an exact texel fetch
BIND(2) RWTexture2D<float2> edges;

#include "post/smaa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SmaaEdgesPush> pc;

#ifndef COLOR_EDGES
#define COLOR_EDGES 0
#endif

// The input at pixel p + o, the border repeated (as the reference's clamp-to-edge sampling).
float3 colorAt(int2 p, int2 o) { return ldr.Load(int3(clamp(p + o, int2(0, 0), int2(pc.size) - 1), 0)).rgb; }

float difference(float3 a, float3 b) {
#if COLOR_EDGES
    float3 d = abs(a - b);
    return max(d.r, max(d.g, d.b));
#else
    // Rec. 709 luma weights on the encoded values, as the reference's luma detection.
    return abs(dot(a - b, float3(0.2126, 0.7152, 0.0722)));
#endif
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 p = int2(id.xy);
    float3 c = colorAt(p, int2(0, 0)), left = colorAt(p, int2(-1, 0)), top = colorAt(p, int2(0, -1));
    float2 delta = float2(difference(c, left), difference(c, top));
    float2 found = float2(delta >= pc.threshold);
    if (!any(found)) { edges[id.xy] = float2(0.0, 0.0); return; }

    // The strongest edge around: right, bottom, and the next ones out to the left and top.
    float around = max(difference(c, colorAt(p, int2(1, 0))), difference(c, colorAt(p, int2(0, 1))));
    around = max(around, max(delta.x, delta.y));
    around = max(around, difference(left, colorAt(p, int2(-2, 0))));
    around = max(around, difference(top, colorAt(p, int2(0, -2))));
    found *= float2(around <= pc.localContrast * delta);
    edges[id.xy] = found;
}
