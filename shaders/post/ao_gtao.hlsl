// Ambient occlusion, `gtao` (Jimenez, Wu, Pesce, Jarabo 2016, "Practical Real-Time Strategies
// for Accurate Indirect Occlusion"). Per pixel, `count` slices: planes through the eye ray, each
// along a screen direction. In each slice the horizon on either side is the highest point of the
// depth buffer within the radius (marched in `steps` samples, denser near the pixel); the
// visible arc between the two horizons is integrated cosine-weighted against the normal
// projected into the slice, in closed form. Averaged over slices this is the cosine-weighted
// visibility of the hemisphere, exact for a height field whose horizons the samples find.
#include "post/ao_common.hlsli"

BIND(0) Texture2D<float> aoDepth;
BIND(1) Texture2D<float2> aoNormal;
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> outAo;
[[vk::push_constant]] ConstantBuffer<AoPush> pc;

// The view-space position at continuous AO texel coordinates x of a point z in front.
float3 positionAt(float2 x, float z) { return viewAt(pc.proj, (x * pc.scale + 0.5) / float2(pc.fullSize), z); }

// How much an occluder `dist` from the point counts: 1 inside the radius, fading to 0 over its
// last `falloff` fraction (a hard cutoff at 0, as the ray-traced reference's).
float occluderWeight(float dist) {
    float fade = pc.falloff * pc.radius;
    return fade > 0.0 ? saturate((pc.radius - dist) / fade) : (dist <= pc.radius ? 1.0 : 0.0);
}

// The horizon's cosine (to the view vector) on one side of a slice: the highest sample, starting
// from the lowest the hemisphere allows. Thin occluders (thickness > 0) let it fall back toward a
// lower sample behind them (the paper's thickness heuristic).
float horizonCos(int2 q, float3 P, float3 V, float2 dir, float radiusTexels, float lowCos, float jitter) {
    float h = lowCos;
    float minT = min(1.0, 1.5 / max(radiusTexels, 1e-3));  // never sample the pixel itself
    for (uint j = 0; j < pc.steps; ++j) {
        float t = (float(j) + jitter) / float(pc.steps);
        t = lerp(minT, 1.0, t * t);  // denser near the point, where occluders matter most
        float2 s = float2(q) + dir * t * radiusTexels;
        if (any(s < 0.0) || any(s > float2(pc.aoSize) - 1.0)) break;
        float z = depthBetween(aoDepth, linearClamp, pc.proj, s, pc.aoSize);
        if (z <= 0.0) continue;  // the sky occludes nothing
        float3 d = positionAt(s, z) - P;
        float dist = length(d);
        float c = lerp(lowCos, dot(d, V) / max(dist, 1e-6), occluderWeight(dist));
        h = c > h ? c : lerp(h, c, pc.thickness);
    }
    return h;
}

// One slice's cosine-weighted visible arc (the paper's eq. 10, both sides) and the same with
// nothing in the way, each weighted by the projected normal's length.
float2 sliceVisibility(float3 P, float3 V, float3 N, int2 q, float phi, float radiusTexels, float jitter) {
    float2 omega = float2(cos(phi), sin(phi));  // AO texels, +y down the screen
    // The view-space direction of the screen direction at the point's depth: the slice plane
    // holds V and this, so every sample along omega lies in it.
    float3 dirV = normalize(float3(omega.x / (float(pc.fullSize.x) * pc.proj.x), omega.y / (float(pc.fullSize.y) * pc.proj.y), 0.0));
    float3 ortho = normalize(dirV - dot(dirV, V) * V);
    float3 axis = cross(ortho, V);
    float3 projN = N - axis * dot(N, axis);
    float projLen = length(projN);
    if (projLen < 1e-4) return 0.0;  // the normal is across the slice: it sees nothing of it
    float cosN = saturate(dot(projN, V) / projLen);
    float n = (dot(ortho, projN) >= 0.0 ? 1.0 : -1.0) * acos(cosN);
    float h1 = acos(horizonCos(q, P, V, omega, radiusTexels, cos(n + 0.5 * PI), jitter));
    float h0 = -acos(horizonCos(q, P, V, -omega, radiusTexels, cos(n - 0.5 * PI), jitter));
    h0 = n + max(h0 - n, -0.5 * PI);
    h1 = n + min(h1 - n, 0.5 * PI);
    float sinN = sin(n);
    float a0 = cosN + 2.0 * h0 * sinN - cos(2.0 * h0 - n);
    float a1 = cosN + 2.0 * h1 * sinN - cos(2.0 * h1 - n);
    return projLen * float2(0.25 * (a0 + a1), cosN + n * sinN);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.aoSize)) return;
    int2 q = int2(id.xy);
    float z = depthAt(aoDepth, pc.proj, q);
    if (z <= 0.0) {
        outAo[id.xy] = float4(1.0, 0.0, 0.0, 0.0);
        return;
    }
    float3 P = positionAt(float2(q), z), V = normalize(-P), N = decodeNormal(aoNormal.Load(int3(q, 0)));
    // The radius in AO texels at this depth.
    float radiusTexels = pc.radius * abs(pc.proj.y) * 0.5 * float(pc.fullSize.y) / (z * pc.scale);
    float2 noise = aoNoise(q, pc.frame);
    // The visible arcs over the open ones, summed over the slices. Averaged over every slice
    // direction the open arcs' weight is exactly 1 (the paper's plain mean); for a few slices
    // one pixel's slices can weigh far more or less than 1 (a normal tilted from the view is
    // seen edge-on in some and face-on in others), so dividing by it keeps an open surface at 1
    // with any slice count and converges to the same value.
    float2 v = 0.0;
    for (uint s = 0; s < pc.count; ++s)
        v += sliceVisibility(P, V, N, q, (float(s) + noise.x) / float(pc.count) * PI, radiusTexels, noise.y);
    outAo[id.xy] = float4(v.y > 1e-6 ? saturate(v.x / v.y) : 1.0, 0.0, 0.0, 0.0);
}
