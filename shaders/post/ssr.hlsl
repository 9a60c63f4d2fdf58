// Screen-space reflections. For pixels with reflectivity > 0, reflect the view ray about the
// normal and search the depth buffer for what it hits:
//  VARIANT 0 `linear` (the thesis): march in view space at a fixed step; the first point behind the
//    stored depth (within `thickness`) is the hit.
//  VARIANT 1 `dda` (McGuire & Mara 2014, "Efficient GPU Screen-Space Ray Tracing"): step in
//    pixels along the projected ray with perspective-correct depth, a stride, per-pixel jitter,
//    a thickness test against the ray's depth span, then binary refinement.
//  VARIANT 2 `hiz` (Uludag 2014, "Hi-Z Screen-Space Cone-Traced Reflections", GPU Pro 5; the
//    traversal of AMD's FidelityFX SSSR): in screen space (pixels, reversed-Z depth, in which the
//    ray is a straight line), step from cell boundary to cell boundary of the closest-depth
//    pyramid, a level up after each cell the ray crosses in front of everything, a level down
//    where it reaches the cell's closest depth, a hit where that happens at level 0.
// All fade at screen edges, toward the ray's end and for back-facing hits; a miss falls back to
// the environment map. Output: rgb = reflected radiance, a = confidence. GLOSSY: the hit's colour
// comes from the colour pyramid at the width of the GGX lobe's cone there (Uludag's cone trace)
// and rough surfaces keep their confidence; without it the sharp hit fades with roughness.
// STOCHASTIC (glossy_method = stochastic; Stachowiak 2015, "Stochastic Screen-Space
// Reflections"): traceStochastic traces one ray per pixel in a direction drawn from the GGX lobe,
// and resolveStochastic averages RESOLVE_RAYS rays of the pixels within RESOLVE_RADIUS of each
// pixel, each weighted by this pixel's lobe over the density it was drawn with. RAYS_AVERAGED:
// how many rays a pixel's reflection ends up averaging, RESOLVE_RAYS times the frames TAA
// accumulates, so that each ray stands for its share of the lobe.
#include "common/brdf.hlsli"
#include "common/noise.hlsli"

#ifndef VARIANT
#define VARIANT 1
#endif
#ifndef GLOSSY
#define GLOSSY 0
#endif
#ifndef STATISTICS
#define STATISTICS 0
#endif
#ifndef VIEW_CORRECTION
#define VIEW_CORRECTION 0
#endif
#ifndef STOCHASTIC
#define STOCHASTIC 0
#endif
#ifndef RESOLVE_RADIUS
#define RESOLVE_RADIUS 3
#endif
#ifndef RESOLVE_RAYS
#define RESOLVE_RAYS 16
#endif
#ifndef RAYS_AVERAGED
#define RAYS_AVERAGED RESOLVE_RAYS
#endif
#ifndef BACK_DEPTH
#define BACK_DEPTH 0
#endif
#ifndef PLANAR
#define PLANAR 0
#endif

BIND(0) Texture2D<float4> hdr;
BIND(1) Texture2D<float> depthTex;
BIND(2) Texture2D<float2> normalTex;
BIND(3) Texture2D<float4> materialTex;
BIND(4) Texture2D<float4> envMap;
BIND(5) SamplerState linearClamp;
BIND(6) RWTexture2D<float4> output;
BIND(7) SamplerState envSampler;
BIND(8) Texture2D<float4> reflection;  // composite: the trace's output
BIND(9) Texture2D<float4> specular;    // composite: lighting's outSpecular (rgb weight, a 1 where the environment was added)
BIND(10) Texture2D<float> backDepthTex;   // trace, BACK_DEPTH: the closest back face's depth (0: none)
BIND(11) Texture2D<float> depthPyramid;   // trace, hiz: the closest depth per cell, level 0 padded
BIND(12) RWTexture2D<float4> hitsOut;     // trace, STATISTICS: hit pixel x, y, steps, confidence
BIND(13) RWTexture2D<float4> rayHitOut;   // traceStochastic: the hit's view position (a miss: the ray's direction), confidence
BIND(14) Texture2D<float4> rayHits;       // resolveStochastic: traceStochastic's rayHitOut
BIND(17) Texture2D<float4> colorPyramid;  // trace, GLOSSY: the image's mean pyramid (post/pyramid.h), every level
BIND(18) Texture2D<float4> planarTex;     // trace, PLANAR: render.planar_reflection's (rgb, coverage; a = -1 off its plane)

#include "post/ssr_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SsrPush> pc;

float viewZ(float d) { return -pc.proj.w / (d + pc.proj.z); }  // reversed-Z depth -> view z (< 0)

float depthOfViewZ(float z) { return -pc.proj.w / z - pc.proj.z; }

float3 viewPos(float2 uv, float d) {
    float2 ndc = uv * 2.0 - 1.0;
    float z = viewZ(d);
    return float3(ndc.x * -z / pc.proj.x, ndc.y * -z / pc.proj.y, z);
}

float2 projectUV(float3 p) {
    float2 ndc = float2(pc.proj.x * p.x, pc.proj.y * p.y) / -p.z;
    return ndc * 0.5 + 0.5;
}

int2 pixelAt(float2 uv) { return clamp(int2(uv * float2(pc.size)), int2(0, 0), int2(pc.size) - 1); }

// Depth is fetched, not filtered (depth formats need not support linear filtering).
float sceneZAt(float2 uv) { return viewZ(depthTex.Load(int3(pixelAt(uv), 0))); }

// The confidence of a hit after `used` of the ray's reach (0 to 1): whole until its last fifth,
// then fading to nothing at its end, so that what leaves reach does not pop in. (A fade over the
// whole reach, as before, blended the environment into every distant hit: a third of a hit 10
// units away at max_distance 30, the demo's emissive panels' streaks on its floor.)
static const float kEndFade = 0.2;
float endFade(float used) { return saturate((1.0 - used) / kEndFade); }

// How far behind the surface seen at pixel px (view z frontZ) a ray may be and still hit it: the
// thickness setting, or the object's own depth there where the back-face pass bounds it and it
// is thinner (a ray that passes just behind a ball's flank, beside its contact with a mirror
// floor, then goes on instead of hitting the air beside the ball). Never more than thickness:
// a ray deep inside a large object would take the colour of its front for its hidden side,
// further from the truth than the environment on the demo (FLIP 0.264 → 0.272 at 640×360). Never
// less than a third of it: a model of parts that pass through each other (the demo's engine)
// has inner back faces just behind its front, which let rays through it in holes.
float thicknessAt(int2 px, float frontZ) {
#if BACK_DEPTH
    float back = backDepthTex.Load(int3(px, 0));
    float extent = back > 0.0 ? frontZ - viewZ(back) : 0.0;
    if (extent > 0.0) return clamp(extent, pc.thickness / 3.0, pc.thickness);
#endif
    return pc.thickness;
}

float3 toWorld(float3 v) { return float3(dot(pc.invView0.xyz, v), dot(pc.invView1.xyz, v), dot(pc.invView2.xyz, v)); }

// The environment's specular light toward dirView: the same lookup lighting makes (common/frame.hlsli).
float3 environment(float3 dirView, float roughness) {
    return skyRadiance(envMap, envSampler, pc.env.w >= 0.5, normalize(toWorld(dirView)), pc.env.x, pc.env.y, pc.envColor.rgb,
                       specularLod(roughness, pc.env.z));
}

// Returns hit uv (xy), confidence in [0,1] (z), 0 on a miss.
float3 traceLinear(float3 P, float3 R, inout uint steps) {
    float t = pc.stride;
    for (uint i = 0; i < pc.maxSteps; ++i, t += pc.stride) {
        ++steps;
        if (t > pc.maxDistance) break;
        float3 Q = P + R * t;
        if (Q.z >= -1e-3) break;  // behind the camera
        float2 uv = projectUV(Q);
        if (any(uv < 0.0) || any(uv > 1.0)) break;
        float sz = sceneZAt(uv);
        if (Q.z <= sz && sz - Q.z < thicknessAt(pixelAt(uv), sz)) return float3(uv, endFade(t / pc.maxDistance));
    }
    return 0.0;
}

float3 traceDDA(float3 P, float3 R, uint2 pixel, inout uint stepCount) {
    float nearZ = -pc.proj.w / (1.0 + pc.proj.z);  // view z of the near plane
    float len = (P.z + R.z * pc.maxDistance > nearZ) ? (nearZ - P.z) / R.z * 0.99 : pc.maxDistance;
    float3 E = P + R * len;
    float2 size = float2(pc.size);
    // Homogeneous screen positions: pixel = (ndc*0.5+0.5)*size, with 1/w = 1/(-z).
    float k0 = 1.0 / -P.z, k1 = 1.0 / -E.z;
    float2 S0 = (float2(pc.proj.x * P.x, pc.proj.y * P.y) * k0 * 0.5 + 0.5) * size;
    float2 S1 = (float2(pc.proj.x * E.x, pc.proj.y * E.y) * k1 * 0.5 + 0.5) * size;
    float3 Q0 = P * k0, Q1 = E * k1;
    float2 delta = S1 - S0;
    if (dot(delta, delta) < 1e-4) return 0.0;
    bool permute = abs(delta.x) < abs(delta.y);
    if (permute) { delta = delta.yx; S0 = S0.yx; S1 = S1.yx; }
    float stepDir = sign(delta.x), invdx = stepDir / delta.x;
    // The stride grows so the whole projected ray fits in maxSteps; refinement restores precision.
    float stride = max(pc.stride, abs(delta.x) / float(pc.maxSteps));
    float2 dS = float2(stepDir, delta.y * invdx) * stride;
    float3 dQ = (Q1 - Q0) * invdx * stride;
    float dk = (k1 - k0) * invdx * stride;
    float j = pc.jitter * pixelHash(pixel);
    float2 S = S0 + dS * j;
    float3 Q = Q0 + dQ * j;
    float k = k0 + dk * j;
    float steps = min(float(pc.maxSteps), abs(delta.x) / stride);
    float prevZ = P.z;
    for (float i = 0; i < steps; i += 1.0) {
        ++stepCount;
        S += dS; Q += dQ; k += dk;
        float rayZ = Q.z / k;  // perspective-correct view z
        float zMin = min(prevZ, rayZ), zMax = max(prevZ, rayZ);
        prevZ = rayZ;
        float2 px = permute ? S.yx : S;
        float2 uv = px / size;
        if (any(uv < 0.0) || any(uv > 1.0)) break;
        float sz = sceneZAt(uv);
        if (zMin <= sz && zMax >= sz - thicknessAt(pixelAt(uv), sz)) {
            // Binary refinement between the previous and this step.
            float2 sa = S - dS, sb = S;
            float3 qa = Q - dQ, qb = Q;
            float ka = k - dk, kb = k;
            stepCount += pc.refine;
            for (uint r = 0; r < pc.refine; ++r) {
                float2 sm = (sa + sb) * 0.5;
                float3 qm = (qa + qb) * 0.5;
                float km = (ka + kb) * 0.5;
                float2 uvm = (permute ? sm.yx : sm) / size;
                if (qm.z / km <= sceneZAt(uvm)) { sb = sm; qb = qm; kb = km; } else { sa = sm; qa = qm; ka = km; }
            }
            float2 hit = (permute ? sb.yx : sb) / size;
            return float3(hit, endFade(i / steps));
        }
    }
    return 0.0;
}

#if VARIANT == 2
// Pixel position and reversed-Z depth of view-space point p: the space the ray is straight in.
float3 screenPoint(float3 p) { return float3(projectUV(p) * float2(pc.size), depthOfViewZ(p.z)); }

float3 hizHit(float3 P, float3 pos) {
    float2 uv = pos.xy / float2(pc.size);
    return float3(uv, endFade(length(viewPos(uv, pos.z) - P) / pc.maxDistance));
}

float3 traceHiZ(float3 P, float3 R, inout uint steps) {
    float nearZ = -pc.proj.w / (1.0 + pc.proj.z);
    float len = (P.z + R.z * pc.maxDistance > nearZ) ? (nearZ - P.z) / R.z * 0.99 : pc.maxDistance;
    float3 o = screenPoint(P), dir = screenPoint(P + R * len) - o;  // the ray is o + t·dir, t in [0, 1]
    if (dot(dir.xy, dir.xy) < 1e-6) return 0.0;
    float3 inv = float3(dir.x != 0.0 ? 1.0 / dir.x : 1e30, dir.y != 0.0 ? 1.0 / dir.y : 1e30, dir.z != 0.0 ? 1.0 / dir.z : 1e30);
    float2 exitSide = step(0.0, dir.xy);                       // the side of a cell the ray leaves through
    float2 nudge = float2(dir.x >= 0.0 ? 1e-3 : -1e-3, dir.y >= 0.0 ? 1e-3 : -1e-3);  // just past it
    int top = int(pc.invView2.w) - 1, mip = 0;
    // Leave the starting pixel first: the surface the ray starts on is not what it hits.
    float2 t0 = (floor(o.xy) + exitSide + nudge - o.xy) * inv.xy;
    float t = min(t0.x, t0.y);
    while (steps < pc.maxSteps) {
        ++steps;
        float3 pos = o + dir * t;
        if (t > 1.0 || any(pos.xy < 0.0) || any(pos.xy >= float2(pc.size))) break;
        float cell = exp2(float(mip));
        float2 c = floor(pos.xy / cell);
        float closest = depthPyramid.Load(int3(c, mip));
        float2 tb2 = ((c + exitSide) * cell + nudge - o.xy) * inv.xy;
        float tb = min(tb2.x, tb2.y);  // where the ray leaves the cell
        if (pos.z > closest) {
            // In front of everything in the cell: the ray either reaches the closest depth inside
            // it (look closer; at level 0 that is the hit) or crosses it (take a bigger cell).
            float tz = dir.z < 0.0 ? (closest - o.z) * inv.z : 1e30;
            if (tz < tb) {
                t = max(t, tz);
                if (mip == 0) return hizHit(P, o + dir * t);
                --mip;
            } else {
                t = tb;
                mip = min(mip + 1, top);
            }
        } else if (mip > 0) {
            --mip;  // something in the cell is in front of the ray: find out at the finer level
        } else if (viewZ(closest) - viewZ(pos.z) < thicknessAt(int2(c), viewZ(closest))) {
            return hizHit(P, pos);  // entered the pixel just behind its surface: it hides the ray
        } else {
            t = tb;  // far behind the pixel's surface: the ray passes behind it
        }
    }
    return 0.0;
}
#endif

// The radiance the hit reflects: the sharp hit, or (GLOSSY) the colour pyramid averaged over the
// footprint at the hit's distance of a cone about R whose half-angle has tangent coneTan (the GGX
// lobe's for Uludag's cone trace, one ray's share of the lobe for STOCHASTIC). The image holds
// each surface's light toward the camera; VIEW_CORRECTION re-aims the part of it that depends
// most on where it is seen from, the hit's own environment reflection (lighting's specular weight
// says how much it added), at the ray's direction instead of the camera's. The weight stays the
// camera's split-sum factor: its n·v is not re-evaluated.
float3 hitRadiance(float3 P, float3 R, float2 hitUV, float3 Nh, float coneTan) {
    int2 px = pixelAt(hitUV);
    float3 Q = viewPos(hitUV, depthTex.Load(int3(px, 0)));
    // The colour at the centre of the pixel the ray hit: between pixels, a hit on a silhouette
    // (a sphere's lowest pixel, seen from the floor at contact) would take in what lies beside it.
    float2 centre = (float2(px) + 0.5) / float2(pc.size);
#if GLOSSY
    float footprint = 2.0 * coneTan * length(Q - P) * (0.5 * abs(pc.proj.y) * float(pc.size.y)) / max(-Q.z, 1e-4);
    float lod = clamp(log2(max(footprint, 1.0)), 0.0, pc.invView0.w - 1.0);
    float3 c = colorPyramid.SampleLevel(linearClamp, centre, lod).rgb;
#else
    float3 c = hdr.Load(int3(px, 0)).rgb;
#endif
#if VIEW_CORRECTION
    float4 w = specular.Load(int3(px, 0));
    float4 mh = materialTex.Load(int3(px, 0));
    if (w.a > 0.0) {
        float3 seen = environment(reflect(normalize(Q), Nh), mh.r), toRay = environment(reflect(R, Nh), mh.r);
        c = max(c + w.rgb * (toRay - seen), 0.0);
    }
#endif
    return c;
}

// What a ray from P along R hit: where (uv), how sure (confidence, 0 on a miss: faded near the
// screen's edges and for surfaces facing away from the ray) and the hit's normal.
struct RayHit {
    float2 uv;
    float conf;
    float3 Nh;
};

RayHit traceRay(float3 P, float3 R, uint2 pixel, inout uint steps) {
#if VARIANT == 0
    float3 hit = traceLinear(P, R, steps);
#elif VARIANT == 1
    float3 hit = traceDDA(P, R, pixel, steps);
#else
    float3 hit = traceHiZ(P, R, steps);
#endif
    RayHit h;
    h.uv = hit.xy;
    h.conf = hit.z;
    h.Nh = float3(0.0, 0.0, 1.0);
    if (h.conf > 0.0) {
        float2 e = min(hit.xy, 1.0 - hit.xy);
        h.conf *= saturate(min(e.x, e.y) * 10.0);
        h.Nh = decodeNormal(normalTex.SampleLevel(linearClamp, hit.xy, 0));
        // A surface facing away from the ray was reached from behind: a guess, faded. (Not
        // fading it within an object the back faces bound, whose hidden side the ray met, was
        // tried: the ball's contact gained, but the linear march, whose steps land inside
        // objects, lost: FLIP 0.116 → 0.143 on scenes/reflections.json at 640×360.)
        h.conf *= saturate(-dot(h.Nh, R) * 4.0);
        h.Nh = normalize(h.Nh);
    }
    return h;
}

// PLANAR: the planar reflection where this pixel lies on its plane (a >= 0). It holds what the
// screen cannot (render/planar_reflection.h) and stands in for the trace there, its coverage as
// the confidence.
bool planarAt(uint2 pixel, out float4 r) {
    r = 0.0;
#if PLANAR
    uint w, h;
    planarTex.GetDimensions(w, h);
    r = planarTex.Load(int3(min(pixel * uint2(w, h) / pc.size, uint2(w, h) - 1), 0));
#endif
    return PLANAR && r.a >= 0.0;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float4 m = materialTex.Load(int3(id.xy, 0));
    float d = depthTex.Load(int3(id.xy, 0));
#if STATISTICS
    hitsOut[id.xy] = float4(-1.0, -1.0, 0.0, 0.0);
#endif
    if (m.b <= 0.0 || d <= 0.0) { output[id.xy] = 0.0; return; }
    float4 planar;
    if (planarAt(id.xy, planar)) { output[id.xy] = planar; return; }
    float3 P = viewPos(uv, d);
    float3 N = decodeNormal(normalTex.Load(int3(id.xy, 0)));
    float3 R = normalize(reflect(normalize(P), N));
    float roughness = m.r;
    uint steps = 0;
    RayHit h = traceRay(P, R, id.xy, steps);
#if !GLOSSY
    h.conf *= 1.0 - roughness;  // a sharp hit stands for less of a wider lobe
#endif
#if STATISTICS
    hitsOut[id.xy] = float4(h.conf > 0.0 ? h.uv * float2(pc.size) : float2(-1.0, -1.0), float(steps), h.conf);
#endif
    float coneTan = pc.invView1.w * roughness * roughness;
    float3 hitColor = h.conf > 0.0 ? hitRadiance(P, R, h.uv, h.Nh, coneTan) : 0.0;
    output[id.xy] = float4(hitColor * h.conf + environment(R, roughness) * (1.0 - h.conf), h.conf);
}

#if STOCHASTIC
// The density over reflected directions L of drawing GGX half vectors with density D(h)(n·h) at
// the view direction v (toward the camera): D(h)(n·h) / (4 v·h).
float lobePdf(float3 N, float3 v, float3 L, float a) {
    float3 H = normalize(v + L);
    return D_GGX(saturate(dot(N, H)), a) * saturate(dot(N, H)) / (4.0 * max(dot(v, H), 1e-4));
}

// How far on screen, in pixels, the lobe's median reflected direction turns from the mirror's
// (kGlossyConeSlope·α, seen as far as the environment): rays of pixels further apart than this
// were drawn about directions this pixel's lobe barely holds. Under kMirrorPixels the lobe takes
// one deterministic mirror ray, as the cone does: a few rays drawn from a lobe that narrow add
// the noise of GGX's long tail for no visible blur (scenes/reflections.json's floor of roughness
// 0.02, 3.5 px at 1280×720: FLIP 0.162 drawn, 0.113 mirrored, against the cone's 0.117).
static const float kMirrorPixels = 4.0;
float lobePixels(float a) { return pc.invView1.w * a * 0.5 * abs(pc.proj.y) * float(pc.size.y); }

// This pixel's point of the ray pattern: interleaved gradient noise (Jimenez 2014) for the angle
// about the normal, which spreads any window's values evenly over [0, 1) so that every resolve
// gathers rays all round the lobe without a tile's seams, and a hash for the angle from it;
// turned by pc.jitter each frame.
float2 rayPattern(uint2 pixel) {
    return pixelSampleShift(pixel, pc.jitter * float2(1.0, 0.7548777));
}

// The environment toward L blurred over one ray's share of the lobe: the solid angle 1/(n·pdf)
// of the n rays averaged (RAYS_AVERAGED), as the GGX lobe of the roughness whose reflected lobe
// covers it (4πα² for small α): filtered importance sampling (Křivánek & Colbert 2008) on the
// prefiltered chain.
float3 environmentForRay(float3 L, float pdf) {
    float angle = 1.0 / (float(RAYS_AVERAGED) * pdf + 1e-8);
    return environment(L, sqrt(sqrt(angle / (4.0 * PI))));
}

// One ray per pixel from the GGX lobe: output rgb = what its hit reflects (0 on a miss), a = its
// density (0: no ray); rayHitOut = where it hit and how sure.
[numthreads(8, 8, 1)]
void traceStochastic(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float4 m = materialTex.Load(int3(id.xy, 0));
    float d = depthTex.Load(int3(id.xy, 0));
    output[id.xy] = 0.0;
    rayHitOut[id.xy] = 0.0;
#if STATISTICS
    hitsOut[id.xy] = float4(-1.0, -1.0, 0.0, 0.0);
#endif
    float4 planar;
    if (m.b <= 0.0 || d <= 0.0 || planarAt(id.xy, planar)) return;  // no ray: the resolve takes the planar reflection
    float3 P = viewPos(uv, d);
    float3 N = decodeNormal(normalTex.Load(int3(id.xy, 0)));
    float3 v = -normalize(P);
    float a = max(m.r * m.r, 2e-3);
    const bool mirror = lobePixels(a) < kMirrorPixels;
    float2 u = rayPattern(id.xy);
    float3 H = mirror ? N : toFrame(N, ggxHalfVector(a, u));
    float3 L = reflect(-v, H);
    if (dot(N, L) <= 1e-4) return;  // below the surface: the resolve counts no ray here
    float pdf = lobePdf(N, v, L, a);
    uint steps = 0;
    RayHit h = traceRay(P, L, id.xy, steps);
#if STATISTICS
    hitsOut[id.xy] = float4(h.conf > 0.0 ? h.uv * float2(pc.size) : float2(-1.0, -1.0), float(steps), h.conf);
#endif
    float3 c = 0.0, where = L;
    if (h.conf > 0.0) {
        int2 px = pixelAt(h.uv);
        where = viewPos(h.uv, depthTex.Load(int3(px, 0)));
        // A mirror ray's cone is the lobe's; a drawn ray's, its share of the lobe: the solid angle
        // 1/(n·pdf) of the n rays averaged. A share wider than that loses light: a bright thing
        // blurred over it darkens this ray, and the neighbouring rays that missed it gain nothing
        // (the demo's emissive panels, FLIP 0.215 with the resolve's 16 rays, 0.185 as a point,
        // 16 frames accumulated).
        float coneTan = mirror ? pc.invView1.w * a : sqrt(1.0 / (PI * float(RAYS_AVERAGED) * pdf + 1e-8));
        c = hitRadiance(P, L, h.uv, h.Nh, coneTan);
    }
    output[id.xy] = float4(c, pdf);
    rayHitOut[id.xy] = float4(where, h.conf);
}

// Whether neighbour q's ray may stand in for this pixel's: a reflective surface at about the
// same depth facing about the same way.
bool sameSurface(int2 q, float z, float3 N) {
    float dq = depthTex.Load(int3(q, 0));
    if (dq <= 0.0 || materialTex.Load(int3(q, 0)).b <= 0.0) return false;
    return abs(viewZ(dq) - z) < 0.05 * abs(z) && dot(decodeNormal(normalTex.Load(int3(q, 0))), N) > 0.9;
}

// The reflection as this pixel's lobe sees the rays around it: the ratio estimator of
// Stachowiak 2015, Σ L·w / Σ w with w = n·l · pdf_here(l) / pdf_drawn, l toward each ray's hit
// (or along it, on a miss), so a bright hit a neighbour's ray found spreads as far as this
// pixel's lobe reaches. What a ray missed (its 1 − confidence) is the environment along it,
// blurred over the ray's share of the lobe (environmentForRay), so a grazing view's stretched
// lobe stretches the sky's reflection too. Output a: the weighted confidence.
[numthreads(8, 8, 1)]
void resolveStochastic(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float4 m = materialTex.Load(int3(id.xy, 0));
    float d = depthTex.Load(int3(id.xy, 0));
    if (m.b <= 0.0 || d <= 0.0) { output[id.xy] = 0.0; return; }
    float4 planar;
    if (planarAt(id.xy, planar)) { output[id.xy] = planar; return; }
    float3 P = viewPos(uv, d);
    float3 N = decodeNormal(normalTex.Load(int3(id.xy, 0)));
    float3 v = -normalize(P);
    float a = max(m.r * m.r, 2e-3);
    // Reuse only the rays of pixels within the lobe's spread on screen: a neighbour further away
    // drew its ray about a direction this lobe barely holds, and with few such rays the ratio
    // estimator (consistent, but biased) blurs. A mirror's ray is its own.
    float spread = lobePixels(a);
    float3 R = normalize(reflect(-v, N));
    if (spread < kMirrorPixels) {
        float4 ray = reflection.Load(int3(id.xy, 0)), hit = rayHits.Load(int3(id.xy, 0));
        output[id.xy] = float4(lerp(environment(R, m.r), ray.rgb, hit.w), ray.a > 0.0 ? hit.w : 0.0);
        return;
    }
    // This pixel's ray and RESOLVE_RAYS - 1 of its neighbours' on a Vogel spiral over the disc
    // of the reuse radius, turned by a hash of the pixel: adjacent pixels share rays without
    // sharing the same set, so a bright ray shows as scattered noise (which TAA averages), not as
    // a square.
    float radius = min(float(RESOLVE_RADIUS), spread);
    float turn = 2.0 * PI * pixelHash(id.xy + uint2(3571u, 1399u));
    float3 sum = 0.0;
    float weight = 0.0, conf = 0.0;
    for (int k = 0; k < RESOLVE_RAYS; ++k) {
        float rk = k == 0 ? 0.0 : radius * sqrt((float(k) - 0.5) / float(RESOLVE_RAYS - 1));
        float phi = float(k) * 2.3999632 + turn;  // the golden angle
        int2 q = int2(id.xy) + int2(round(rk * float2(cos(phi), sin(phi))));
        if (any(q < 0) || any(q >= int2(pc.size))) continue;
        bool own = all(q == int2(id.xy));
        if (own && k > 0) continue;  // a neighbour's offset that rounded to this pixel
        float4 ray = reflection.Load(int3(q, 0));
        if (ray.a <= 0.0 || (!own && !sameSurface(q, P.z, N))) continue;
        float4 hit = rayHits.Load(int3(q, 0));
        float3 L = hit.w > 0.0 ? normalize(hit.xyz - P) : hit.xyz;
        float NoL = dot(N, L);
        if (NoL <= 0.0) continue;
        // This pixel's own ray was drawn from this lobe: its ratio is 1 (recomputing it from
        // the hit's depth would lose a near-mirror's spike).
        float w = own ? NoL : NoL * lobePdf(N, v, L, a) / ray.a;
        float3 env = hit.w < 1.0 ? environmentForRay(L, ray.a) : 0.0;
        sum += lerp(env, ray.rgb, hit.w) * w;
        weight += w;
        conf += hit.w * w;
    }
    output[id.xy] = weight > 0.0 ? float4(sum / weight, conf / weight) : float4(environment(R, m.r), 0.0);
}
#endif

// composite = brdf (post/ssr.h): the environment's specular light that lighting added (weight ×
// environment toward R) is replaced by the trace's reflection with the same weight. Where the
// trace found nothing its output is that environment, and the pixel is left as it was.
[numthreads(8, 8, 1)]
void composite(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float3 c = hdr.Load(int3(id.xy, 0)).rgb;
    float4 m = materialTex.Load(int3(id.xy, 0));
    float d = depthTex.Load(int3(id.xy, 0));
    if (m.b <= 0.0 || d <= 0.0) { output[id.xy] = float4(c, 1.0); return; }
    float2 uv = (float2(id.xy) + 0.5) / float2(pc.size);
    float3 R = normalize(reflect(normalize(viewPos(uv, d)), decodeNormal(normalTex.Load(int3(id.xy, 0)))));
    float4 w = specular.Load(int3(id.xy, 0));
    float3 r = reflection.Load(int3(id.xy, 0)).rgb;
    output[id.xy] = float4(c + pc.envColor.w * w.rgb * (r - w.a * environment(R, m.r)), 1.0);
}
