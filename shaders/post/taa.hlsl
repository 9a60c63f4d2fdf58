// TAA resolve (post/taa.h): one output pixel per thread. This frame's nearest sample is blended
// into the reprojected history in a tone-mapped space (c / (1 + max(rgb)), Karis 2014), after the
// history is bounded by the sample's 3×3 neighbourhood in YCoCg:
//   NEIGHBOURHOOD 0  none: the history as it is (accumulation alone)
//                 1  clamp to the neighbourhood's min/max box
//                 2  clip toward the centre of the box mean ± gamma·σ (Salvi 2016), within min/max
//   HISTORY_FILTER 0 bilinear, 1 Catmull-Rom (five bilinear taps)
// The blend weight: a still pixel averages its frames evenly (weight 1/n for the n-th) until the
// history holds 1/minBlend - 1 frames' weight; when upscaling, a sample counts by exp(-2 d²), d
// its distance from the output pixel's centre in output pixels.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> current;        // render size, linear HDR
BIND(1) Texture2D<float> depthTex;        // render size, reversed Z
BIND(2) Texture2D<float2> velocityTex;    // render size, UV units, current minus previous
BIND(3) Texture2D<float4> historyColor;   // output size, tone-mapped (toWeighted) RGB
BIND(4) Texture2D<float2> historyState;   // output size: distance from the camera, weight held
BIND(5) SamplerState linearClamp;
BIND(6) RWTexture2D<float4> outColor;
BIND(7) RWTexture2D<float4> outState;
BIND(8) RWTexture2D<float4> outHistory;   // this frame's result, tone-mapped: the next frame's history

#include "post/taa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<TaaPush> pc;

float3 toYCoCg(float3 c) { return float3(0.25 * c.r + 0.5 * c.g + 0.25 * c.b, 0.5 * c.r - 0.5 * c.b, -0.25 * c.r + 0.5 * c.g - 0.25 * c.b); }
float3 fromYCoCg(float3 c) { return float3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z); }
float distanceOf(float d) { return pc.proj.w / (d + pc.proj.z); }  // reversed-Z depth -> -view z

// The history at `uv` (kept tone-mapped, so that resampling a bright edge cannot smear it into
// its neighbours as linear HDR would): bilinear, or Catmull-Rom's 4×4 taps as five bilinear ones (the two middle
// taps of each axis merged; weights of the cubic with tension 0.5).
float3 sampleHistory(float2 uv) {
#if HISTORY_FILTER == 0
    return historyColor.SampleLevel(linearClamp, uv, 0).rgb;
#else
    float2 size = float2(pc.outputSize);
    float2 pos = uv * size;
    float2 c1 = floor(pos - 0.5) + 0.5;
    float2 f = pos - c1;
    float2 w0 = f * (-0.5 + f * (1.0 - 0.5 * f));
    float2 w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
    float2 w2 = f * (0.5 + f * (2.0 - 1.5 * f));
    float2 w3 = f * f * (-0.5 + 0.5 * f);
    float2 w12 = w1 + w2;
    float2 t0 = (c1 - 1.0) / size, t3 = (c1 + 2.0) / size, t12 = (c1 + w2 / w12) / size;
    float3 sum = historyColor.SampleLevel(linearClamp, float2(t12.x, t0.y), 0).rgb * (w12.x * w0.y);
    sum += historyColor.SampleLevel(linearClamp, float2(t0.x, t12.y), 0).rgb * (w0.x * w12.y);
    sum += historyColor.SampleLevel(linearClamp, t12, 0).rgb * (w12.x * w12.y);
    sum += historyColor.SampleLevel(linearClamp, float2(t3.x, t12.y), 0).rgb * (w3.x * w12.y);
    sum += historyColor.SampleLevel(linearClamp, float2(t12.x, t3.y), 0).rgb * (w12.x * w3.y);
    float total = w12.x * w0.y + w0.x * w12.y + w12.x * w12.y + w3.x * w12.y + w12.x * w3.y;
    return max(sum / total, 0.0);  // the negative lobes may undershoot
#endif
}

// Moves h toward the box's centre until it lies in the box (Playdead's clip, 2016).
float3 clipToBox(float3 h, float3 lo, float3 hi) {
    float3 centre = 0.5 * (lo + hi), extent = 0.5 * (hi - lo) + 1e-6;
    float3 v = h - centre;
    float3 a = abs(v / extent);
    float m = max(a.x, max(a.y, a.z));
    return m > 1.0 ? centre + v / m : h;
}

struct Neighbourhood {
    float3 centre, lo, hi, mean, sigma;
    int2 nearest;     // the pixel of the 3×3 nearest the camera: its motion is the pixel's
    float depth[9];   // reversed-Z depth of the 3×3, row by row
};

Neighbourhood neighbourhood(int2 ip) {
    Neighbourhood n;
    float3 m1 = 0.0, m2 = 0.0;
    n.lo = 1e9;
    n.hi = -1e9;
    n.centre = 0.0;
    n.nearest = ip;
    float nearestDepth = -1.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int2 p = clamp(ip + int2(dx, dy), int2(0, 0), int2(pc.renderSize) - 1);
            float3 c = toYCoCg(toWeighted(max(current.Load(int3(p, 0)).rgb, 0.0)));
            m1 += c;
            m2 += c * c;
            n.lo = min(n.lo, c);
            n.hi = max(n.hi, c);
            if (dx == 0 && dy == 0) n.centre = c;
            float d = depthTex.Load(int3(p, 0));
            n.depth[(dy + 1) * 3 + dx + 1] = d;
            if (d > nearestDepth) {  // reversed Z: larger is nearer
                nearestDepth = d;
                n.nearest = p;
            }
        }
    n.mean = m1 / 9.0;
    n.sigma = sqrt(max(m2 / 9.0 - n.mean * n.mean, 0.0));
    return n;
}

// Whether the history at `prevUv` shows a surface that is still here: its distance from the
// previous camera matches what one of this frame's 3×3 samples around `ip` would have had then
// (distances moved by the camera's motion). Matching any of the nine keeps an edge pixel, whose
// sample flips between the two sides under the jitter; a surface that has left the
// neighbourhood (what a moving object uncovers) matches none.
bool sameSurface(Neighbourhood n, int2 ip, float2 samplePos, float2 prevUv) {
    if ((pc.flags & TAA_DEPTH_REJECTION) == 0) return true;
    int2 t = clamp(int2(prevUv * float2(pc.outputSize)), int2(0, 0), int2(pc.outputSize) - 1);
    float before = historyState.Load(int3(t, 0)).x;
    bool found = false;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int2 p = clamp(ip + int2(dx, dy), int2(0, 0), int2(pc.renderSize) - 1);
            float dist = distanceOf(n.depth[(dy + 1) * 3 + dx + 1]);
            float2 ndc = (samplePos + float2(p - ip)) / float2(pc.renderSize) * 2.0 - 1.0;
            float3 pv = float3(ndc.x * dist / pc.proj.x, ndc.y * dist / pc.proj.y, -dist);
            float expected = -mul(pc.viewToPrevView, float4(pv, 1.0)).z;
            found = found || abs(before - expected) <= pc.depthTolerance * expected;
        }
    return found;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outputSize)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.outputSize);
    // The render pixel whose sample lies nearest this output pixel's centre; pixel i samples the
    // unjittered image at i + 0.5 - jitter.
    float2 q = uv * float2(pc.renderSize);
    int2 ip = clamp(int2(floor(q + pc.jitter)), int2(0, 0), int2(pc.renderSize) - 1);
    float2 samplePos = float2(ip) + 0.5 - pc.jitter;
    float2 dOut = (samplePos - q) * float2(pc.outputSize) / float2(pc.renderSize);
    float w = (pc.flags & TAA_UPSCALE) != 0 ? exp(-2.0 * dot(dOut, dOut)) : 1.0;

    Neighbourhood n = neighbourhood(ip);
    float2 prevUv = uv - velocityTex.Load(int3(n.nearest, 0));
    bool onScreen = all(prevUv >= 0.0) && all(prevUv <= 1.0);
    bool keep = (pc.flags & TAA_HISTORY) != 0 && onScreen && sameSurface(n, ip, samplePos, prevUv);

    float held = 0.0;
    float3 h = n.centre;
    if (keep) {
        held = min(historyState.SampleLevel(linearClamp, prevUv, 0).y, 1.0 / pc.minBlend - 1.0);
        h = toYCoCg(saturate(sampleHistory(prevUv)));
#if NEIGHBOURHOOD == 1
        h = clamp(h, n.lo, n.hi);
#elif NEIGHBOURHOOD == 2
        h = clipToBox(h, max(n.lo, n.mean - pc.gamma * n.sigma), min(n.hi, n.mean + pc.gamma * n.sigma));
#endif
    }
    float alpha = held + w > 0.0 ? w / (held + w) : 1.0;
    float3 c = lerp(h, n.centre, alpha);
    float3 rgb = saturate(fromYCoCg(c));
    outColor[id.xy] = float4(fromWeighted(rgb), 1.0);
    outHistory[id.xy] = float4(rgb, 1.0);
    outState[id.xy] = float4(distanceOf(n.depth[4]), held + w, 0.0, 0.0);
}
