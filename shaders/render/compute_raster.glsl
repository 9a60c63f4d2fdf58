#version 460
// The compute rasterizer (render.geometry = compute, render/compute_raster.h): the visibility
// buffer's depth and triangle ids, or a depth-only shadow map, without the fixed-function
// rasterizer. After Nanite's software rasterizer (Karis et al., "Nanite: A Deep Dive",
// SIGGRAPH 2021) and Schütz, Kerbl & Wimmer 2021, "Rendering Point Clouds with Compute
// Shaders and Vertex Order Optimization": every pixel is one 64-bit word, depth in the high
// half and the id in the low half, written with atomicMax, so the nearest triangle wins
// without any ordering between threads.
//
// GLSL, not HLSL: glslang's HLSL front end has no 64-bit atomics. One file, four stages
// chosen by STAGE (one pipeline each), run in this order by one graph pass:
//   0 setup   one workgroup per cluster (128 triangles of one instance): instance and cluster
//             bounds against the frustum, then one thread per triangle: fetch, transform,
//             clip, cull; small triangles rasterized here, large ones queued
//   1 bin     one workgroup per queued triangle: its 16×16 tiles that its edges may touch
//             become (tile, triangle) pairs
//   2 tile    one workgroup of 16×16 threads per pair, a pixel each: a screen-filling floor
//             spreads over many workgroups instead of serialising on one thread
//   3 unpack  the 64-bit words to the id (R32_UINT) and depth (R32F) images
// TARGET chooses what is drawn:
//   0 ids     the view's (the camera's, or the planar reflection's mirrored one, whose clip
//             plane is clipped against as a sixth plane), 64-bit words of depth and id
//   1 shadow  the light's matrix, no face culling, depth only
//   2 back    SSR's back-face depth: the camera's matrix, back faces only, double-sided and
//             alpha-masked instances left out (as render/back_depth.hlsl's pass), depth only
// Depth only (DEPTH_ONLY): 32-bit words of depth bits (positive floats order as unsigned
// integers), no unpack (C++ copies the words into a D32 image).
// SAMPLES > 1 (MSAA, ids only): a word per sample at Vulkan's standard sample locations (spec,
// "Multisampling"), a pixel's samples side by side; each sample is covered by the top-left rule
// at its own position and takes the depth plane's value there, as the hardware's per-sample
// coverage and depth are, and unpack writes multisampled id and depth images.
//
// Rasterization follows Vulkan's rules so the result matches the hardware pass pixel for pixel
// (Vulkan 1.3 spec, "Rasterization" > "Polygons"): vertices snapped to 8 sub-pixel bits, pixel
// centres at +0.5, the top-left rule, integer edge functions (Pineda 1988; Giesen, "Triangle
// rasterization in practice", 2013), so an edge shared by two triangles gives each pixel to
// exactly one of them. Depth is z/w interpolated linearly in screen space, as the hardware does.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "render/hlsl_types.glsl"
#include "common/scene_data.hlsli"

#ifndef STAGE
#define STAGE 0
#endif
#ifndef TARGET
#define TARGET 0
#endif
#ifndef SAMPLES
#define SAMPLES 1
#endif
#define DEPTH_ONLY (TARGET != 0)
#ifndef SNAPPED_DEPTH
#define SNAPPED_DEPTH 0
#endif

layout(set = 0, binding = 0, std140) uniform FrameBlock { FrameConstants frame; };
// InstanceData (common/scene_data.hlsli) is five matrices: modelView, normalView, modelViewProj, …
layout(set = 0, binding = 1, std430) readonly buffer Instances { mat4 instanceMatrices[]; };
// DrawRecord (render/visibility_data.hlsli): (firstTriangle, triangleCount, firstIndex,
// vertexOffset), (material, flags, pad, pad).
layout(set = 0, binding = 2, std430) readonly buffer Draws { uvec4 draws[]; };
layout(set = 0, binding = 3, std430) readonly buffer Indices { uint indices[]; };
// The scene's Vertex (asset/scene.h): 12 floats, the position first.
layout(set = 0, binding = 4, std430) readonly buffer Vertices { float vertices[]; };
// Per cluster (render/compute_raster.cpp): (instance, first triangle in its mesh, count, 0),
// the object-space box's min and max (xyz as float bits).
layout(set = 0, binding = 5, std430) readonly buffer Clusters { uvec4 clusters[]; };
// Per instance, its mesh's object-space box: min, max.
layout(set = 0, binding = 6, std430) readonly buffer InstanceBounds { vec4 instanceBounds[]; };
#if DEPTH_ONLY
layout(set = 0, binding = 7, std430) buffer Raster { uint raster[]; };
#else
layout(set = 0, binding = 7, std430) buffer Raster { uint64_t raster[]; };
#endif
// Large triangles, 4 words each (storeTri), and the (tile, triangle) pairs.
layout(set = 0, binding = 8, std430) buffer Large { uvec4 large[]; };
layout(set = 0, binding = 9, std430) buffer Pairs { uvec2 pairs[]; };
// Overflows: triangles that found the queue or the pair list full and were rasterized by their
// own thread instead (slower, never lost).
layout(set = 0, binding = 10, std430) buffer Counters { uint largeCount, pairCount, largeOverflow, pairOverflow; };
#if !DEPTH_ONLY && STAGE == 3 && SAMPLES > 1
layout(set = 0, binding = 11, r32ui) uniform writeonly uimage2DMS outId;
layout(set = 0, binding = 12, r32f) uniform writeonly image2DMS outDepth;
#elif !DEPTH_ONLY && STAGE == 3
layout(set = 0, binding = 11, r32ui) uniform writeonly uimage2D outId;
layout(set = 0, binding = 12, r32f) uniform writeonly image2D outDepth;
#endif

// render/compute_raster.cpp's ComputeRasterPush.
layout(push_constant) uniform Push {
    uint width, height;
    uint clusterCount;
    uint largeCapacity, pairCapacity;
    float guard;  // the guard band: clip x and y to ±guard·w, so fixed-point coordinates stay within ±2^29
    uint pad0, pad1;
} pc;

const uint DRAW_TWO_SIDED = 1u, DRAW_MIRRORED = 2u, DRAW_ALPHA_MASK = 4u;  // render/visibility_data.hlsli
const int ONE = 256, HALF = 128;                     // 8 sub-pixel bits
const int TILE = 16;                                 // the bin stage's tiles, one workgroup's pixels
const int SMALL = 16;                                // bounding boxes up to SMALL² pixels stay on their thread
const uint NO_PAIR = 0xffffffffu;

// The sample positions within a pixel in 1/16 pixel (Vulkan's standard locations), and their
// offsets from the pixel centre in fixed point (1/ONE pixel).
#if SAMPLES == 2
const ivec2 SAMPLE_AT[2] = ivec2[2](ivec2(12, 12), ivec2(4, 4));
#elif SAMPLES == 4
const ivec2 SAMPLE_AT[4] = ivec2[4](ivec2(6, 2), ivec2(14, 6), ivec2(2, 10), ivec2(10, 14));
#elif SAMPLES == 8
const ivec2 SAMPLE_AT[8] = ivec2[8](ivec2(9, 5), ivec2(7, 11), ivec2(13, 9), ivec2(5, 3), ivec2(3, 13), ivec2(1, 7), ivec2(11, 15),
                                    ivec2(15, 1));
#else
const ivec2 SAMPLE_AT[1] = ivec2[1](ivec2(8, 8));
#endif
ivec2 sampleOffset(int s) { return SAMPLE_AT[s] * (ONE / 16) - HALF; }
// Where in a pixel its samples may lie (fixed point): the centre alone, or 1/16 to 15/16.
const int SAMPLE_LO = SAMPLES == 1 ? HALF : ONE / 16, SAMPLE_HI = SAMPLES == 1 ? HALF : ONE - ONE / 16;

// A triangle ready to rasterize: fixed-point vertices ordered so that its doubled area is
// positive (every edge function is then positive inside), the pixels its box may cover, its
// depth plane (z at p0 and its screen derivatives) and its id.
struct Tri {
    ivec2 v0, v1, v2;
    ivec4 box;  // inclusive pixel range: min xy, max xy
    vec2 p0;
    float z0, dzdx, dzdy;
    uint id;
};

mat4 clipFromObject(uint instance) {
#if TARGET == 1
    return frame.shadowFromView * instanceMatrices[instance * 5u];
#else
    return instanceMatrices[instance * 5u + 2u];
#endif
}

// ---- rasterization -------------------------------------------------------------------------

// The edge function of a→b at p (twice the signed area of a, b, p): positive on the inside.
int64_t edgeAt(ivec2 a, ivec2 b, ivec2 p) {
    return int64_t(b.x - a.x) * int64_t(p.y - a.y) - int64_t(b.y - a.y) * int64_t(p.x - a.x);
}
// The top-left rule (y down, interior on the positive side): a top edge is horizontal going
// +x, a left edge goes up. Pixels exactly on other edges belong to the neighbour: bias -1.
int64_t edgeBias(ivec2 a, ivec2 b) {
    int dx = b.x - a.x, dy = b.y - a.y;
    return (dy < 0 || (dy == 0 && dx > 0)) ? int64_t(0) : int64_t(-1);
}

// Sample s of pixel (x, y), at (x, y) + its position in the pixel.
void writeSample(Tri t, int x, int y, int s) {
    vec2 at = vec2(SAMPLE_AT[s]) / 16.0;
    float z = t.z0 + t.dzdx * (float(x) + at.x - t.p0.x) + t.dzdy * (float(y) + at.y - t.p0.y);
    // Beyond the far plane (the hardware clips there) or not nearer than the cleared 0 (the
    // hardware's GREATER test fails): nothing. The near side is clipped geometrically.
    if (!(z > 0.0)) return;
    z = min(z, 1.0);
    uint i = (uint(y) * pc.width + uint(x)) * uint(SAMPLES) + uint(s);
#if DEPTH_ONLY
    atomicMax(raster[i], floatBitsToUint(z));
#else
    // The low half is ~id: at equal depth the smaller id wins, as the first-drawn triangle does
    // under the hardware's GREATER test. ~id is never 0 (ids stay below 2^32 - 1), so a word is
    // 0 only where nothing was drawn.
    atomicMax(raster[i], (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(~t.id));
#endif
}

// Every pixel centre (every sample, with MSAA) of lo..hi (inclusive) inside t, stepping the edge
// functions incrementally.
void rasterRect(Tri t, ivec2 lo, ivec2 hi) {
    ivec2 c = lo * ONE + HALF;
    int64_t e0 = edgeAt(t.v1, t.v2, c) + edgeBias(t.v1, t.v2);
    int64_t e1 = edgeAt(t.v2, t.v0, c) + edgeBias(t.v2, t.v0);
    int64_t e2 = edgeAt(t.v0, t.v1, c) + edgeBias(t.v0, t.v1);
    // One pixel right changes a→b's function by -(b.y - a.y)·ONE, one down by (b.x - a.x)·ONE.
    int64_t x0 = -int64_t(t.v2.y - t.v1.y) * ONE, x1 = -int64_t(t.v0.y - t.v2.y) * ONE, x2 = -int64_t(t.v1.y - t.v0.y) * ONE;
    int64_t y0 = int64_t(t.v2.x - t.v1.x) * ONE, y1 = int64_t(t.v0.x - t.v2.x) * ONE, y2 = int64_t(t.v1.x - t.v0.x) * ONE;
#if SAMPLES > 1
    // Each sample's edge functions: the centre's plus its offset along each edge's gradient.
    int64_t o0[SAMPLES], o1[SAMPLES], o2[SAMPLES];
    [[unroll]] for (int s = 0; s < SAMPLES; ++s) {
        ivec2 d = sampleOffset(s);
        o0[s] = edgeAt(t.v1, t.v2, t.v1 + d), o1[s] = edgeAt(t.v2, t.v0, t.v2 + d), o2[s] = edgeAt(t.v0, t.v1, t.v0 + d);
    }
#endif
    for (int y = lo.y; y <= hi.y; ++y) {
        int64_t r0 = e0, r1 = e1, r2 = e2;
        for (int x = lo.x; x <= hi.x; ++x) {
#if SAMPLES == 1
            if ((r0 | r1 | r2) >= 0) writeSample(t, x, y, 0);
#else
            [[unroll]] for (int s = 0; s < SAMPLES; ++s)
                if ((r0 + o0[s] | r1 + o1[s] | r2 + o2[s]) >= 0) writeSample(t, x, y, s);
#endif
            r0 += x0, r1 += x1, r2 += x2;
        }
        e0 += y0, e1 += y1, e2 += y2;
    }
}

// ---- the large-triangle queue --------------------------------------------------------------

void storeTri(uint slot, Tri t) {
    large[slot * 4u + 0u] = uvec4(ivec4(t.v0, t.v1));
    large[slot * 4u + 1u] = uvec4(uvec2(t.v2), t.id, floatBitsToUint(t.dzdy));
    large[slot * 4u + 2u] = uvec4(t.box);
    large[slot * 4u + 3u] = floatBitsToUint(vec4(t.p0, t.z0, t.dzdx));
}

Tri loadTri(uint slot) {
    uvec4 a = large[slot * 4u], b = large[slot * 4u + 1u], c = large[slot * 4u + 2u], d = large[slot * 4u + 3u];
    Tri t;
    t.v0 = ivec2(a.xy), t.v1 = ivec2(a.zw), t.v2 = ivec2(b.xy);
    t.id = b.z, t.dzdy = uintBitsToFloat(b.w);
    t.box = ivec4(c);
    t.p0 = uintBitsToFloat(d.xy), t.z0 = uintBitsToFloat(d.z), t.dzdx = uintBitsToFloat(d.w);
    return t;
}

#if STAGE == 0
// ---- setup ---------------------------------------------------------------------------------

// False when all eight corners of the box lie outside one frustum plane of clip space (-w ≤ x, y ≤ w,
// 0 ≤ z ≤ w); those half-spaces are linear in clip space, so the test holds behind the eye too.
bool boxVisible(mat4 m, vec3 lo, vec3 hi) {
    uint shared_ = 63u;
    for (int i = 0; i < 8; ++i) {
        vec4 c = m * vec4(mix(lo, hi, vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)), 1.0);
        uint out_ = (c.x < -c.w ? 1u : 0u) | (c.x > c.w ? 2u : 0u) | (c.y < -c.w ? 4u : 0u) | (c.y > c.w ? 8u : 0u) |
                    (c.z < 0.0 ? 16u : 0u) | (c.z > c.w ? 32u : 0u);
        shared_ &= out_;
    }
    return shared_ == 0u;
}

// The view's clip plane in clip space: dot(userPlane, c) is the G-buffer pass's clip distance,
// dot(frame.clipPlane, view position), because c = proj · view position. The camera's (0, 0, 0, 1)
// gives 1 everywhere and clips nothing; the shadow map has none (0: never negative).
vec4 userPlane;

// Signed distance to the clip planes: the near plane (z ≤ w) and the guard band (|x|, |y| ≤
// guard·w), which keep the projection finite and the fixed-point coordinates in range, and the
// view's clip plane.
const int CLIP_PLANES = 6;
float planeDistance(vec4 c, int plane) {
    float g = pc.guard * c.w;
    return plane == 0 ? c.w - c.z : plane == 1 ? g - c.x : plane == 2 ? g + c.x : plane == 3 ? g - c.y : plane == 4 ? g + c.y
                                                                                                                     : dot(userPlane, c);
}
uint outcode(vec4 c) {
    uint o = 0u;
    for (int p = 0; p < CLIP_PLANES; ++p) o |= planeDistance(c, p) < 0.0 ? 1u << p : 0u;
    // The viewport's own planes and the far plane, for rejection only.
    return o | (c.x < -c.w ? 64u : 0u) | (c.x > c.w ? 128u : 0u) | (c.y < -c.w ? 256u : 0u) | (c.y > c.w ? 512u : 0u) |
           (c.z < 0.0 ? 1024u : 0u);
}

// Snaps, culls back faces, orders the vertices and finds the box and depth plane; false when
// the triangle covers no pixel centre (degenerate, back-facing, between pixel centres, off-screen).
bool setupTri(vec4 c0, vec4 c1, vec4 c2, uint flags, uint id, out Tri t) {
    vec2 scale = vec2(pc.width, pc.height) * 0.5;
    vec3 z = vec3(c0.z / c0.w, c1.z / c1.w, c2.z / c2.w);
    // The viewport transform as the spec writes it, (w/2)·x_ndc + (x + w/2), in one rounding (fma):
    // on NVIDIA it cut the demo's worst depth difference against the hardware's from 4.5e-5 to
    // 1.3e-5 and removed the near-plane case's (measured on an H200 and an H100, docs/geometry.md).
    vec2 s0 = fma(c0.xy / c0.w, scale, scale), s1 = fma(c1.xy / c1.w, scale, scale), s2 = fma(c2.xy / c2.w, scale, scale);
    ivec2 f0 = ivec2(roundEven(s0 * ONE)), f1 = ivec2(roundEven(s1 * ONE)), f2 = ivec2(roundEven(s2 * ONE));
    int64_t area = edgeAt(f0, f1, f2);
    if (area == 0) return false;  // degenerate: the hardware draws nothing
    // Vulkan's facing: a = -area/2 in framebuffer coordinates, counter-clockwise (a > 0) is front;
    // a mirroring transform makes clockwise the front (VK_FRONT_FACE_CLOCKWISE in the raster path).
    bool front = (area < 0) != ((flags & DRAW_MIRRORED) != 0u);
#if TARGET == 2
    if (front) return false;  // the back faces' depth: front faces culled
#else
    if (!front && (flags & DRAW_TWO_SIDED) == 0u) return false;
#endif
    if (area < 0) {
        ivec2 f = f1; f1 = f2; f2 = f;
        vec2 s = s1; s1 = s2; s2 = s;
        z = z.xzy;
    }
    ivec2 lo = max((min(f0, min(f1, f2)) - SAMPLE_HI + ONE - 1) >> 8, ivec2(0));
    ivec2 hi = min((max(f0, max(f1, f2)) - SAMPLE_LO) >> 8, ivec2(pc.width, pc.height) - 1);
    if (any(greaterThan(lo, hi))) return false;
    // The depth plane's window coordinates: the hardware's convention differs by device
    // (render/compute_raster.cpp depthFromSnappedVertices). Lavapipe interpolates depth through
    // the unsnapped vertices, NVIDIA through the snapped ones; on a tiny far triangle snapping
    // moves a vertex by a large part of its size, so the wrong choice costs ~1e-3 relative depth.
#if SNAPPED_DEPTH
    s0 = vec2(f0) / float(ONE), s1 = vec2(f1) / float(ONE), s2 = vec2(f2) / float(ONE);
#endif
    vec2 d1 = s1 - s0, d2 = s2 - s0;
    float det = d1.x * d2.y - d1.y * d2.x;
    float dz1 = z.y - z.x, dz2 = z.z - z.x;
    t.v0 = f0, t.v1 = f1, t.v2 = f2;
    t.box = ivec4(lo, hi);
    t.p0 = s0, t.z0 = z.x;
    t.dzdx = det != 0.0 ? (dz1 * d2.y - dz2 * d1.y) / det : 0.0;
    t.dzdy = det != 0.0 ? (dz2 * d1.x - dz1 * d2.x) / det : 0.0;
    t.id = id;
    return true;
}

void emitTri(vec4 c0, vec4 c1, vec4 c2, uint flags, uint id) {
    Tri t;
    if (!setupTri(c0, c1, c2, flags, id, t)) return;
    if (t.box.z - t.box.x < SMALL && t.box.w - t.box.y < SMALL) {
        rasterRect(t, t.box.xy, t.box.zw);
        return;
    }
    uint slot = atomicAdd(largeCount, 1u);
    if (slot < pc.largeCapacity) {
        storeTri(slot, t);
    } else {
        atomicAdd(largeOverflow, 1u);
        rasterRect(t, t.box.xy, t.box.zw);
    }
}

// Sutherland & Hodgman 1974, one plane. The crossing point is computed from the inside vertex
// toward the outside one whichever way the edge is walked, so two triangles sharing an edge get
// bit-identical new vertices and the shared edge stays watertight.
const int MAXV = 9;
int clipPolygon(inout vec4 poly[MAXV], int n, int plane) {
    vec4 outp[MAXV];
    int m = 0;
    for (int i = 0; i < n; ++i) {
        vec4 a = poly[i], b = poly[(i + 1) % n];
        float da = planeDistance(a, plane), db = planeDistance(b, plane);
        if (da >= 0.0) outp[m++] = a;
        if ((da >= 0.0) != (db >= 0.0))
            outp[m++] = da >= 0.0 ? mix(a, b, da / (da - db)) : mix(b, a, db / (db - da));
    }
    poly = outp;
    return m;
}

// A triangle crossing the near plane or the guard band: clipped to a convex polygon, drawn as a fan.
void emitClipped(vec4 c0, vec4 c1, vec4 c2, uint flags, uint id, uint planes) {
    vec4 poly[MAXV];
    poly[0] = c0, poly[1] = c1, poly[2] = c2;
    int n = 3;
    for (int p = 0; p < CLIP_PLANES && n >= 3; ++p)
        if ((planes & (1u << p)) != 0u) n = clipPolygon(poly, n, p);
    for (int i = 2; i < n; ++i) emitTri(poly[0], poly[i - 1], poly[i], flags, id);
}

vec4 fetchClip(mat4 m, uint index, uint vertexOffset) {
    uint v = (index + vertexOffset) * 12u;
    return m * vec4(vertices[v], vertices[v + 1u], vertices[v + 2u], 1.0);
}

shared bool clusterVisible;

layout(local_size_x = 128) in;
void main() {
    uint cluster = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (cluster >= pc.clusterCount) return;  // the same for the whole workgroup
    uvec4 head = clusters[cluster * 3u];
    uint instance = head.x;
    mat4 m = clipFromObject(instance);
    // Instance culling, then cluster culling, once per workgroup before any triangle work.
    if (gl_LocalInvocationIndex == 0u)
        clusterVisible = boxVisible(m, instanceBounds[instance * 2u].xyz, instanceBounds[instance * 2u + 1u].xyz) &&
                         boxVisible(m, uintBitsToFloat(clusters[cluster * 3u + 1u].xyz), uintBitsToFloat(clusters[cluster * 3u + 2u].xyz));
    barrier();
    if (!clusterVisible || gl_LocalInvocationIndex >= head.z) return;
    uint tri = head.y + gl_LocalInvocationIndex;
    uvec4 draw = draws[instance * 2u];
#if TARGET == 1
    uint flags = DRAW_TWO_SIDED;  // the shadow map culls no faces, as the raster shadow pass
    userPlane = vec4(0.0);
#else
    uint flags = draws[instance * 2u + 1u].y;
    userPlane = frame.clipPlane * frame.invProj;  // transpose(invProj) · plane
#endif
#if TARGET == 2
    // Open and cut-out surfaces bound no object (render/back_depth.hlsl's pass leaves them out).
    if ((flags & (DRAW_TWO_SIDED | DRAW_ALPHA_MASK)) != 0u) return;
#endif
    uint i = draw.z + tri * 3u;
    vec4 c0 = fetchClip(m, indices[i], draw.w), c1 = fetchClip(m, indices[i + 1u], draw.w), c2 = fetchClip(m, indices[i + 2u], draw.w);
    uint o0 = outcode(c0), o1 = outcode(c1), o2 = outcode(c2);
    if ((o0 & o1 & o2) != 0u) return;  // all three outside one plane
    uint id = 1u + draw.x + tri;
    uint crossing = (o0 | o1 | o2) & ((1u << CLIP_PLANES) - 1u);
    if (crossing != 0u)
        emitClipped(c0, c1, c2, flags, id, crossing);
    else
        emitTri(c0, c1, c2, flags, id);
}

#elif STAGE == 1
// ---- bin -----------------------------------------------------------------------------------

// Whether any pixel centre (sample) of lo..hi may lie inside t: each edge function's largest
// value over the rectangle (at the corner its gradient points to) must pass. Conservative, cheap.
bool rectTouched(Tri t, ivec2 lo, ivec2 hi) {
    ivec2 a[3] = ivec2[3](t.v1, t.v2, t.v0), b[3] = ivec2[3](t.v2, t.v0, t.v1);
    for (int e = 0; e < 3; ++e) {
        ivec2 d = b[e] - a[e];
        ivec2 c = ivec2(d.y <= 0 ? hi.x * ONE + SAMPLE_HI : lo.x * ONE + SAMPLE_LO, d.x >= 0 ? hi.y * ONE + SAMPLE_HI : lo.y * ONE + SAMPLE_LO);
        if (edgeAt(a[e], b[e], c) + edgeBias(a[e], b[e]) < 0) return false;
    }
    return true;
}

bool tileTouched(Tri t, ivec2 tile) {
    ivec2 lo = max(tile * TILE, t.box.xy), hi = min(tile * TILE + TILE - 1, t.box.zw);
    return all(lessThanEqual(lo, hi)) && rectTouched(t, lo, hi);
}

ivec2 tileOf(ivec4 tiles, uint k) {
    int across = tiles.z - tiles.x + 1;
    return tiles.xy + ivec2(int(k) % across, int(k) / across);
}

shared uint groupPairs, groupBase;

// One workgroup per queued triangle, its 64 threads sharing the triangle's tiles: a screen-
// filling floor's thousands of tiles (16 000 in a 2048² shadow map) are tested 64 at a time, not
// walked by one thread while the rest of the GPU waits. Each thread counts its tiles, the group
// reserves their sum in the pair list with one atomic, and each thread writes its own run.
void binTri(uint slot) {
    Tri t = loadTri(slot);
    ivec4 tiles = t.box / TILE;
    uint total = uint((tiles.z - tiles.x + 1) * (tiles.w - tiles.y + 1)), lane = gl_LocalInvocationIndex;
    if (lane == 0u) groupPairs = 0u;
    barrier();
    uint mine = 0u;
    for (uint k = lane; k < total; k += 64u) mine += tileTouched(t, tileOf(tiles, k)) ? 1u : 0u;
    uint at = atomicAdd(groupPairs, mine);
    barrier();
    if (lane == 0u) groupBase = atomicAdd(pairCount, groupPairs);
    barrier();
    uint base = groupBase, count = groupPairs;
    if (base + count > pc.pairCapacity) {
        // The list is full: mark what was reserved within it as empty and draw the triangle here,
        // a row per thread.
        for (uint k = base + lane; k < min(base + count, pc.pairCapacity); k += 64u) pairs[k] = uvec2(NO_PAIR);
        if (lane == 0u) atomicAdd(pairOverflow, 1u);
        for (int y = t.box.y + int(lane); y <= t.box.w; y += 64) rasterRect(t, ivec2(t.box.x, y), ivec2(t.box.z, y));
    } else {
        at += base;
        for (uint k = lane; k < total; k += 64u) {
            ivec2 tile = tileOf(tiles, k);
            if (tileTouched(t, tile)) pairs[at++] = uvec2(uint(tile.x) | (uint(tile.y) << 16), slot);
        }
    }
    barrier();  // groupPairs and groupBase are read before the next triangle resets them
}

// A fixed grid of workgroups striding over the queue (see render/compute_raster.cpp for why).
layout(local_size_x = 64) in;
void main() {
    uint n = min(largeCount, pc.largeCapacity);
    for (uint i = gl_WorkGroupID.x; i < n; i += gl_NumWorkGroups.x) binTri(i);
}

#elif STAGE == 2
// ---- tile ----------------------------------------------------------------------------------

layout(local_size_x = 16, local_size_y = 16) in;
void main() {
    uint n = min(pairCount, pc.pairCapacity);
    for (uint p = gl_WorkGroupID.x; p < n; p += gl_NumWorkGroups.x) {
        uvec2 pair = pairs[p];
        if (pair.x == NO_PAIR) continue;
        Tri t = loadTri(pair.y);
        ivec2 px = ivec2(pair.x & 0xffffu, pair.x >> 16) * TILE + ivec2(gl_LocalInvocationID.xy);
        if (all(greaterThanEqual(px, t.box.xy)) && all(lessThanEqual(px, t.box.zw))) rasterRect(t, px, px);
    }
}

#elif STAGE == 3 && !DEPTH_ONLY
// ---- unpack --------------------------------------------------------------------------------

layout(local_size_x = 8, local_size_y = 8) in;
void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    for (int s = 0; s < SAMPLES; ++s) {
        uint64_t v = raster[(p.y * pc.width + p.x) * uint(SAMPLES) + uint(s)];
        uvec4 id = uvec4(v == 0ul ? 0u : ~uint(v), 0u, 0u, 0u);
        vec4 depth = vec4(uintBitsToFloat(uint(v >> 32)), 0.0, 0.0, 0.0);
#if SAMPLES > 1
        imageStore(outId, ivec2(p), s, id);
        imageStore(outDepth, ivec2(p), s, depth);
#else
        imageStore(outId, ivec2(p), id);
        imageStore(outDepth, ivec2(p), depth);
#endif
    }
}
#endif
