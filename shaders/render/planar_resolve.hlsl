// The planar reflection's resolve (render/planar_reflection.h). For each pixel of the camera's
// view that lies on the reflecting plane and faces along its normal, the reflected light is the
// mean, weighted by n·l, of the light along SAMPLES directions l drawn from the GGX lobe (the
// estimator of the study's ray-traced reference and of the split sum's prefiltered term). Each
// direction, mirrored in the plane, is a ray the mirrored view sees from the camera's side: its
// hit is taken at the distance the mirrored depth gives where the ray lands (once corrected), and
// its light from the mirrored image's mean pyramid over the ray's share of the lobe, the solid
// angle 1/(n·pdf) (filtered importance sampling, Křivánek & Colbert 2008), or from the
// environment map along the ray itself where the mirrored view drew nothing (its alpha is
// coverage, its sky black). The rays follow the lobe, so a grazing view's reflection stretches
// toward the viewer as the reference's does. A lobe under two pixels wide takes the mirror ray
// alone, sharp, and the environment prefiltered to its roughness.
// Output: rgb the reflected radiance, a its coverage by surfaces; a = -1 off the plane.
#include "common/brdf.hlsli"
#include "common/noise.hlsli"

#ifndef SAMPLES
#define SAMPLES 32
#endif
#ifndef MARCH
#define MARCH 10
#endif

BIND(0) ConstantBuffer<FrameConstants> frame;  // the camera's
BIND(1) Texture2D<float> depthTex;
BIND(2) Texture2D<float2> normalTex;
BIND(3) Texture2D<float4> materialTex;
BIND(4) Texture2D<float4> mirrorColor;  // the mirrored view's lit image, every level of its mean pyramid
BIND(5) Texture2D<float> mirrorDepth;
BIND(6) Texture2D<float4> envMap;
BIND(7) SamplerState envSampler;
BIND(8) SamplerState linearClamp;
BIND(9) RWTexture2D<float4> output;

#include "render/planar_resolve_push.hlsli"
[[vk::push_constant]] ConstantBuffer<PlanarResolvePush> pc;

float3 environment(float3 dirView, float roughness) {
    float3 d = normalize(mul((float3x3)frame.invView, dirView));
    return frameSky(envMap, envSampler, frame.envParams, frame.envColor.rgb, d, specularLod(roughness, frame.envParams.z));
}

// Where the mirrored view shows view-space point Q (of the mirrored scene): the camera's uv of Q,
// upside down.
float2 mirrorUvOf(float3 Q) {
    float2 uv = clipToUv(mul(frame.proj, float4(Q, 1.0)));
    return float2(uv.x, 1.0 - uv.y);
}

// The mirrored view's reversed-Z depth at `muv` (0: nothing drawn, or outside its image).
float mirrorDepthAt(float2 muv) {
    if (any(muv < 0.0) || any(muv > 1.0)) return 0.0;
    int2 p = min(int2(muv * float2(pc.mirrorSize)), int2(pc.mirrorSize) - 1);
    return mirrorDepth.Load(int3(p, 0));
}

// The mirrored scene's point at `muv` in the camera's view space (the mirrored view's space).
float3 mirrorPointAt(float2 muv, float d) { return viewPosition(frame.invProj, float2(muv.x, 1.0 - muv.y), d); }

// Where the mirrored ray from P along D first passes behind what the mirrored view drew, at the
// distances |P|·2^(j/2 - 5), j = 0..MARCH-1, from P: the distance (0: none) and where it lands
// (muv). A point counts when it lies behind the drawn surface by less than the step that
// reached it.
float marchMirror(float3 P, float3 D, out float2 muv) {
    float s = length(P) / 16.0, before = 0.0;
    for (int j = 0; j < MARCH; ++j, before = s, s *= 2.0) {
        float3 Q = P + s * D;
        muv = mirrorUvOf(Q);
        if (Q.z >= 0.0 || any(muv < 0.0) || any(muv > 1.0)) return 0.0;
        float dk = mirrorDepthAt(muv);
        if (dk > 0.0) {
            float behind = length(Q) - length(mirrorPointAt(muv, dk));
            if (behind >= 0.0 && behind <= s - before) return s;
        }
    }
    return 0.0;
}

// The light along direction L from P (L toward the plane's front side), seen through a cone of
// half-angle tangent coneTan: the ray mirrored, D, lands in the mirrored image at distance t
// (the mirror ray's hit: a glossy lobe's rays are taken to end about as far), or, where the
// mirror ray met nothing (t = 0), where its march meets something. The environment, blurred to
// `envRoughness`, fills what the mirrored view did not draw.
float4 lightAlong(float3 P, float3 L, float3 n, float t, float coneTan, float envRoughness) {
    float3 D = L - 2.0 * dot(L, n) * n;
    float2 muv;
    bool marched = t <= 0.0;
    if (!marched) {
        muv = mirrorUvOf(P + t * D);
    } else {
        t = marchMirror(P, D, muv);
        if (t <= 0.0) return float4(environment(L, envRoughness), 0.0);
    }
    float3 Q = P + t * D;
    float4 c = 0.0;
    if (all(muv >= 0.0) && all(muv <= 1.0) && Q.z < 0.0) {
        float footprint = 2.0 * coneTan * t * 0.5 * abs(frame.proj[1][1]) * float(pc.mirrorSize.y) / max(-Q.z, 1e-4);
        c = mirrorColor.SampleLevel(linearClamp, muv, clamp(log2(max(footprint, 1.0)), 0.0, pc.levels - 1.0));
        // A marched ray hit what it found: the mean of the surfaces under its cone, not thinned by
        // the sky beside them (which the ray, having hit, does not see).
        if (marched && c.a > 0.0) c = float4(c.rgb / c.a, 1.0);
    }
    return float4(c.rgb + (1.0 - c.a) * environment(L, envRoughness), c.a);
}

// This pixel's shift of the ray set, turned each frame by the R2 sequence's step while frames
// accumulate (frame.ambient.w, the frame's index then), so that TAA averages other rays each
// frame; held still otherwise.
float2 sampleShift(uint2 p) { return pixelSampleShift(p, frame.ambient.w * float2(0.6180340, 0.7548777)); }

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float d = depthTex.Load(int3(id.xy, 0));
    float4 m = materialTex.Load(int3(id.xy, 0));
    float3 N = decodeNormal(normalTex.Load(int3(id.xy, 0)));
    float3 P = viewPosition(frame.invProj, uv, d);
    float4 plane = frame.reflectionPlane;
    bool onPlane = d > 0.0 && m.b > 0.0 && abs(dot(plane.xyz, P) + plane.w) <= pc.tolerance * length(P) && dot(N, plane.xyz) > 0.99;
    if (!onPlane) { output[id.xy] = float4(0.0, 0.0, 0.0, -1.0); return; }
    float3 n = plane.xyz, V = -normalize(P), R = reflect(-V, N);
    // The mirror ray's hit: the mirrored image at this very pixel.
    float dm = mirrorDepthAt(float2(uv.x, 1.0 - uv.y));
    float t = dm > 0.0 ? length(mirrorPointAt(float2(uv.x, 1.0 - uv.y), dm) - P) : 0.0;
    float roughness = m.r, a = max(roughness * roughness, 2e-3);
    // The lobe's width on screen at the hit (the sky's: its angle).
    float3 Q = P + (t > 0.0 ? t : 1e4) * (R - 2.0 * dot(R, n) * n);
    float lobePixels = 2.0 * pc.coneSlope * a * (t > 0.0 ? t : 1e4) * 0.5 * abs(frame.proj[1][1]) * float(pc.mirrorSize.y) / max(-Q.z, 1e-4);
    if (lobePixels < 2.0) { output[id.xy] = lightAlong(P, R, n, t, 0.0, roughness); return; }
    // Where nothing was drawn within twice the lobe's width of the mirror ray's landing, every
    // ray leaves for the sky: none marches (four fifths of the demo's floor; on the H100 at
    // 1080p the resolve took 0.88 ms with every ray marching).
    bool near = t > 0.0 || mirrorColor.SampleLevel(linearClamp, float2(uv.x, 1.0 - uv.y), clamp(log2(2.0 * lobePixels), 0.0, pc.levels - 1.0)).a > 0.0;
    float4 sum = 0.0;
    float weight = 0.0;
    float2 shift = sampleShift(id.xy);
    for (uint i = 0; i < SAMPLES; ++i) {
        float2 u = frac(float2((float(i) + 0.5) / float(SAMPLES), radicalInverse(i)) + shift);
        float3 H = toFrame(N, ggxHalfVector(a, u));
        float3 L = reflect(-V, H);
        float NoL = dot(N, L);
        if (NoL <= 0.0) continue;
        // pdf of L: D(h)(n·h) / (4 v·h); the ray stands for the solid angle 1/(SAMPLES·pdf), a
        // cone of that solid angle in the mirrored image. The environment is read along the ray
        // unblurred, as the reference's rays read it: blurred over the ray's share (the GGX lobe
        // of 4πα² = share, on the prefiltered mips) the demo's floor at 640×360 measured FLIP
        // 0.157 on its pixels, at half that roughness 0.136, unblurred 0.125 (the screen-space
        // bound: 0.111). Noise the unblurred rays add is left to TAA, which turns the ray set.
        float NoH = saturate(dot(N, H));
        float pdf = D_GGX(NoH, a) * NoH / (4.0 * max(dot(V, H), 1e-4));
        float share = 1.0 / (float(SAMPLES) * pdf + 1e-8);
        // Its cone: half the radius of a disc of that solid angle. The mean pyramid's box and
        // its trilinear reads blur more than the disc (measured on the demo at 640×360: the full
        // radius gave hiz 0.1725 and stochastic 0.1627, half 0.1710 and 0.1543).
        float coneTan = 0.5 * sqrt(share / PI);
        // Environment roughness 0: the map itself, along the ray.
        sum += (near ? lightAlong(P, L, n, t, coneTan, 0.0) : float4(environment(L, 0.0), 0.0)) * NoL;
        weight += NoL;
    }
    output[id.xy] = weight > 0.0 ? sum / weight : float4(environment(R, roughness), 0.0);
}
