#version 460
// Visibility resolve (compute): the G-buffer from the visibility buffer's ids, one dispatch per
// texture set (render::textureSets: the materials that bind the same textures; each dispatch
// binds its set's, reads each pixel's own material parameters, and skips the tiles that show no
// material of its set). A dispatch per material cost a full-screen grid of workgroups for each,
// nearly all of which only read their tile's class and returned.
// Per pixel: the id's instance by binary search over the draw records, the triangle's three
// vertices from the scene's buffers, perspective-correct barycentrics at the pixel centre and one
// pixel to the right and below (exact, from clip coordinates: no clipping needed, a vertex
// behind the camera included), the attributes interpolated with them, and the material as the
// G-buffer pass evaluates it (render/surface.hlsli, which evaluateSurface below follows line by
// line; tests/render/geometry_paths_test.cpp holds the two to the same image). The texture
// derivatives are the barycentrics' one-pixel differences, as a pixel quad's would be.
// With MSAA_SAMPLES > 1 (Schied & Dachsbacher 2015's idea, kept simple): each distinct id among
// a pixel's samples is evaluated once, at the pixel centre as the G-buffer pass's fragment
// shader is, and written to the samples it covers, so only edge pixels cost more than one.
// Writes what render/gbuffer.hlsl writes, through storage images: albedo as display-encoded
// (sRGB) values in a UNORM image, since sRGB formats cannot be storage images; lighting decodes
// it (ALBEDO_ENCODED). The dispatch with writeEmpty also clears the samples nothing covers.
// GLSL, not HLSL: glslang's HLSL has no multisampled storage images.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "render/hlsl_types.glsl"
#include "common/scene_data.hlsli"
#include "render/visibility_data.hlsli"

#ifndef MSAA_SAMPLES
#define MSAA_SAMPLES 1
#endif

layout(set = 0, binding = 0, std140) uniform FrameBlock { FrameConstants frame; };
layout(set = 0, binding = 1, std430) readonly buffer InstanceBlock { InstanceData instances[]; };
layout(set = 0, binding = 2, std430) readonly buffer MaterialBlock { MaterialData materials[]; };
layout(set = 0, binding = 3) uniform texture2D baseColorTex;
layout(set = 0, binding = 4) uniform texture2D normalTex;
layout(set = 0, binding = 5) uniform texture2D metalRoughTex;  // glTF: g roughness, b metallic
layout(set = 0, binding = 6) uniform texture2D occlusionTex;   // r
layout(set = 0, binding = 7) uniform texture2D emissiveTex;
layout(set = 0, binding = 8) uniform texture2D specularTex;    // Blinn-Phong specular map (r)
layout(set = 0, binding = 9) uniform sampler baseColorSampler;
layout(set = 0, binding = 10) uniform sampler normalSampler;
layout(set = 0, binding = 11) uniform sampler metalRoughSampler;
layout(set = 0, binding = 12) uniform sampler occlusionSampler;
layout(set = 0, binding = 13) uniform sampler emissiveSampler;
layout(set = 0, binding = 14) uniform sampler specularSampler;
layout(set = 0, binding = 15, std430) readonly buffer DrawBlock { DrawRecord draws[]; };
layout(set = 0, binding = 16, std430) readonly buffer VertexBlock { float vertexWords[]; };  // render's Vertex: 12 floats
layout(set = 0, binding = 17, std430) readonly buffer IndexBlock { uint indices[]; };
#if MSAA_SAMPLES > 1
layout(set = 0, binding = 18) uniform utexture2DMS visibilityId;
#define OUT_IMAGE image2DMS
#define STORE(image, p, s, v) imageStore(image, p, s, v)
#define LOAD_ID(p, s) texelFetch(visibilityId, p, s).r
#else
layout(set = 0, binding = 18) uniform utexture2D visibilityId;
#define OUT_IMAGE image2D
#define STORE(image, p, s, v) imageStore(image, p, v)
#define LOAD_ID(p, s) texelFetch(visibilityId, p, 0).r
#endif
layout(set = 0, binding = 19) uniform writeonly OUT_IMAGE outAlbedo;
layout(set = 0, binding = 20) uniform writeonly OUT_IMAGE outNormal;
layout(set = 0, binding = 21) uniform writeonly OUT_IMAGE outMaterial;
layout(set = 0, binding = 22) uniform writeonly OUT_IMAGE outEmissive;
layout(set = 0, binding = 23) uniform writeonly OUT_IMAGE outVelocity;
// Per 8×8 tile (a workgroup's pixels), from the CLASSIFY dispatch that runs first: x, y the
// bits (s mod 64) of the texture sets its samples show, z nonzero when a sample shows nothing. A
// set's dispatch skips the tiles without its bit, so each costs what its pixels cost.
#if CLASSIFY
layout(set = 0, binding = 24, rgba32ui) uniform writeonly uimage2D tileClasses;
#else
layout(set = 0, binding = 24, rgba32ui) uniform readonly uimage2D tileClasses;
#endif
layout(push_constant) uniform PushBlock { VisibilityResolvePush pc; };
layout(local_size_x = 8, local_size_y = 8) in;

// ---- as common/frame.hlsli ----
vec2 signNotZero(vec2 v) { return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0); }
vec2 octWrap(vec2 v) { return (1.0 - abs(v.yx)) * signNotZero(v); }
vec2 encodeNormal(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    return n.z >= 0.0 ? n.xy : octWrap(n.xy);
}
vec2 clipToUv(vec4 clip) { return clip.xy / clip.w * 0.5 + 0.5; }
vec3 srgbEncode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
}

// ---- as render/surface.hlsli ----
struct SurfaceInput {
    vec3 normal;            // view space, interpolated
    vec4 tangent;           // view space xyz, w the bitangent's sign
    vec2 uv, uvDx, uvDy;    // and its change over one pixel in x and in y (the mip selection)
    vec4 clipNow, clipPrev; // unjittered clip positions now and in the previous frame
    bool front;
};

struct GBufferTexel {
    vec4 albedo;
    vec2 normal;
    vec4 material;
    vec4 emissive;
    vec2 velocity;
};

#define SAMPLE_SURFACE(tex, smp, i) textureGrad(sampler2D(tex, smp), i.uv, i.uvDx, i.uvDy)

GBufferTexel evaluateSurface(MaterialData m, SurfaceInput i) {
    uint flags = uint(m.params2.z);
    vec4 base = m.baseColor * SAMPLE_SURFACE(baseColorTex, baseColorSampler, i);
    vec3 n = normalize(i.normal);
    vec3 t = i.tangent.xyz - n * dot(n, i.tangent.xyz);
    float tl = length(t);
    if (tl > 1e-6 && (flags & MAT_NORMAL_MAP) != 0u) {
        vec3 ts = SAMPLE_SURFACE(normalTex, normalSampler, i).xyz * 2.0 - 1.0;
        t /= tl;
        vec3 b = cross(n, t) * i.tangent.w;
        n = normalize(ts.x * t + ts.y * b + ts.z * n);
    }
    if (!i.front) n = -n;  // double-sided: the back face's normal faces the viewer

    vec4 mr = SAMPLE_SURFACE(metalRoughTex, metalRoughSampler, i);
    float ao = SAMPLE_SURFACE(occlusionTex, occlusionSampler, i).r;
    bool phong = (flags & MAT_BLINN_PHONG) != 0u;
    float roughness = phong ? sqrt(2.0 / (m.params.w + 2.0)) : m.params.x * mr.g;
    float second = phong ? m.params.z * SAMPLE_SURFACE(specularTex, specularSampler, i).r / 4.0 : m.params.y * mr.b;

    GBufferTexel o;
    o.albedo = vec4(base.rgb, ao);
    o.normal = encodeNormal(n);
    o.material = vec4(clamp(roughness, 0.0, 1.0), clamp(second, 0.0, 1.0), m.params2.x, phong ? 1.0 : 0.0);
    o.emissive = vec4(m.emissive.rgb * SAMPLE_SURFACE(emissiveTex, emissiveSampler, i).rgb, 1.0);
    o.velocity = clipToUv(i.clipNow) - clipToUv(i.clipPrev);
    return o;
}

// ---- the triangle behind an id ----
// The last draw whose first triangle is at or before `drawn`: its instance.
uint findInstance(uint drawn) {
    uint lo = 0u, hi = pc.instanceCount;
    while (hi - lo > 1u) {
        uint mid = (lo + hi) / 2u;
        if (draws[mid].firstTriangle <= drawn) lo = mid;
        else hi = mid;
    }
    return lo;
}

struct Vertex {
    vec3 position, normal;
    vec4 tangent;
    vec2 uv;
};

Vertex loadVertex(uint index) {
    uint a = index * 12u;
    Vertex v;
    v.position = vec3(vertexWords[a], vertexWords[a + 1u], vertexWords[a + 2u]);
    v.normal = vec3(vertexWords[a + 3u], vertexWords[a + 4u], vertexWords[a + 5u]);
    v.tangent = vec4(vertexWords[a + 6u], vertexWords[a + 7u], vertexWords[a + 8u], vertexWords[a + 9u]);
    v.uv = vec2(vertexWords[a + 10u], vertexWords[a + 11u]);
    return v;
}

// Perspective-correct barycentrics of NDC point p in the triangle with clip positions c0..c2:
// the weights l with sum(l·c).xy = p·sum(l·c).w and sum(l) = 1 (a point on the triangle that
// projects to p), which is the cross product of the two constraints' coefficient vectors.
vec3 barycentrics(vec4 c0, vec4 c1, vec4 c2, vec2 p) {
    vec3 w = vec3(c0.w, c1.w, c2.w);
    vec3 l = cross(vec3(c0.x, c1.x, c2.x) - p.x * w, vec3(c0.y, c1.y, c2.y) - p.y * w);
    return l / (l.x + l.y + l.z);
}

vec4 interpolate(vec3 l, vec4 a, vec4 b, vec4 c) { return l.x * a + l.y * b + l.z * c; }

// The surface of drawn triangle `drawn` (of instance `instance`) seen through pixel p.
GBufferTexel surfaceAt(ivec2 p, uint drawn, uint instance) {
    DrawRecord d = draws[instance];
    uint first = d.firstIndex + 3u * (drawn - d.firstTriangle);
    Vertex v0 = loadVertex(indices[first] + d.vertexOffset), v1 = loadVertex(indices[first + 1u] + d.vertexOffset),
           v2 = loadVertex(indices[first + 2u] + d.vertexOffset);
    InstanceData inst = instances[instance];
    vec4 c0 = inst.modelViewProj * vec4(v0.position, 1.0), c1 = inst.modelViewProj * vec4(v1.position, 1.0),
         c2 = inst.modelViewProj * vec4(v2.position, 1.0);
    vec2 ndc = (vec2(p) + 0.5) * frame.viewport.zw * 2.0 - 1.0, step = 2.0 * frame.viewport.zw;
    vec3 l = barycentrics(c0, c1, c2, ndc);
    vec3 lx = barycentrics(c0, c1, c2, ndc + vec2(step.x, 0.0)), ly = barycentrics(c0, c1, c2, ndc + vec2(0.0, step.y));

    SurfaceInput si;
    si.normal = mat3(inst.normalView) * (l.x * v0.normal + l.y * v1.normal + l.z * v2.normal);
    vec4 t = interpolate(l, v0.tangent, v1.tangent, v2.tangent);
    si.tangent = vec4(mat3(inst.modelView) * t.xyz, t.w * inst.normalView[3][3]);
    si.uv = l.x * v0.uv + l.y * v1.uv + l.z * v2.uv;
    si.uvDx = (lx.x * v0.uv + lx.y * v1.uv + lx.z * v2.uv) - si.uv;
    si.uvDy = (ly.x * v0.uv + ly.y * v1.uv + ly.z * v2.uv) - si.uv;
    mat4 now = inst.modelViewProjUnjittered, prev = inst.prevModelViewProjUnjittered;
    si.clipNow = interpolate(l, now * vec4(v0.position, 1.0), now * vec4(v1.position, 1.0), now * vec4(v2.position, 1.0));
    si.clipPrev = interpolate(l, prev * vec4(v0.position, 1.0), prev * vec4(v1.position, 1.0), prev * vec4(v2.position, 1.0));
    // Which side the viewer sees, as the rasterizer's front face decides it: the winding on
    // screen, which is the sign of the clip positions' (x, y, w) determinant (w0·w1·w2 times the
    // projected triangle's doubled area; Olano & Greer 1997), negative for counter-clockwise in
    // Vulkan's framebuffer, flipped for a mirroring instance. Taken on screen, not in view space:
    // the planar reflection's mirrored view flips y in its projection.
    float winding = determinant(mat3(c0.xyw, c1.xyw, c2.xyw));
    si.front = (d.flags & DRAW_MIRRORED) != 0u ? winding > 0.0 : winding < 0.0;
    return evaluateSurface(materials[d.material], si);
}

void store(ivec2 p, int s, GBufferTexel o) {
    STORE(outAlbedo, p, s, vec4(srgbEncode(o.albedo.rgb), o.albedo.a));
    STORE(outNormal, p, s, vec4(o.normal, 0.0, 0.0));
    STORE(outMaterial, p, s, o.material);
    STORE(outEmissive, p, s, o.emissive);
    STORE(outVelocity, p, s, vec4(o.velocity, 0.0, 0.0));
}

#if CLASSIFY
shared uint tileBits[3];

void main() {
    if (gl_LocalInvocationIndex == 0u) tileBits[0] = tileBits[1] = tileBits[2] = 0u;
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (all(lessThan(gl_GlobalInvocationID.xy, uvec2(frame.viewport.xy))))
        for (int s = 0; s < MSAA_SAMPLES; ++s) {
            uint id = LOAD_ID(p, s);
            if (id == 0u) {
                atomicOr(tileBits[2], 1u);
                continue;
            }
            uint m = draws[findInstance(id - 1u)].textureSet;
            atomicOr(tileBits[(m >> 5) & 1u], 1u << (m & 31u));
        }
    barrier();
    if (gl_LocalInvocationIndex == 0u) imageStore(tileClasses, ivec2(gl_WorkGroupID.xy), uvec4(tileBits[0], tileBits[1], tileBits[2], 0u));
}
#else
// Whether this workgroup's tile holds a sample of this dispatch's texture set (or, for the
// dispatch that clears, an empty one).
bool tileNeeded() {
    uvec4 c = imageLoad(tileClasses, ivec2(gl_WorkGroupID.xy));
    uint m = pc.textureSet, bits = ((m >> 5) & 1u) == 0u ? c.x : c.y;
    return ((bits >> (m & 31u)) & 1u) != 0u || (pc.writeEmpty != 0u && c.z != 0u);
}

void main() {
    if (!tileNeeded()) return;
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(gl_GlobalInvocationID.xy, uvec2(frame.viewport.xy)))) return;
    uint ids[MSAA_SAMPLES];
    for (int s = 0; s < MSAA_SAMPLES; ++s) ids[s] = LOAD_ID(p, s);
    uint done = 0u;  // samples already written (bits)
    for (int s = 0; s < MSAA_SAMPLES; ++s) {
        if ((done & (1u << s)) != 0u) continue;
        uint covered = 0u;  // the samples showing this sample's id
        for (int t = s; t < MSAA_SAMPLES; ++t)
            if (ids[t] == ids[s]) covered |= 1u << t;
        done |= covered;
        GBufferTexel o;
        if (ids[s] == 0u) {
            if (pc.writeEmpty == 0u) continue;
            o = GBufferTexel(vec4(0.0), vec2(0.0), vec4(0.0), vec4(0.0), vec2(0.0));
        } else {
            uint drawn = ids[s] - 1u, instance = findInstance(drawn);
            if (draws[instance].textureSet != pc.textureSet) continue;
            o = surfaceAt(p, drawn, instance);
        }
        for (int t = s; t < MSAA_SAMPLES; ++t)
            if ((covered & (1u << t)) != 0u) store(p, t, o);
    }
}
#endif
