// Motion blur, variant `reconstruction` (post/motion_blur.h), after McGuire, Hennessy, Bukowski,
// Osman 2012, "A Reconstruction Filter for Plausible Motion Blur": each pixel X gathers taps
// along its tiles' neighbour maximum Vn (the longest motion that can reach it), on both sides,
// jittered per pixel. The paper's tests decide what each tap Y gives:
//  - a soft depth compare says whether Y lies in front of X (f) and whether behind it (b); level
//    surfaces are both;
//  - Y in front (or level) covers X while its own blur reaches it: the cylinder of Y's motion
//    (the paper weighs this case by a cone, and the case of both moving by a product of
//    cylinders; one box for both here, so that a constant motion spreads an object evenly over
//    its streak, as an open shutter does);
//  - what X's motion uncovers is the background behind it: taps behind X weighted by the cone
//    of X's motion (leaving out level taps that cover X: they are X's own moving surface).
// Unlike the paper's weighted average (its centre weighs 1/|V[X]| against one unit per tap,
// which in a 1-D model of its listing takes a 1-pixel line's streak to 1.25× its energy at a
// half-motion of 4 px and 2.7× at 8 px), the taps are a quadrature over the line: each stands for
// the h pixels between taps and covers X by h / (2|V[Y]|) (its light spread over its motion);
// what covers X is composited over X's own pixel, present for 1 / (2|V[X]|) of the exposure, and
// the background fills the rest. A streak then holds the energy of what made it.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> colour;       // linear HDR
BIND(1) Texture2D<float> depthTex;      // reversed Z
BIND(2) Texture2D<float2> velocityTex;  // UV per frame
BIND(3) Texture2D<float2> neighbours;   // per tile: the longest half-motion (pixels) of its 3×3 tiles
BIND(4) SamplerState linearClamp;       // unused: addFullscreenPass binds it
BIND(5) RWTexture2D<float4> output;

#include "post/motion_blur_push.hlsli"
[[vk::push_constant]] ConstantBuffer<MotionBlurPush> pc;
#include "post/motion_blur_common.hlsli"

// The soft depth compare's extent, relative to the nearer distance: surfaces nearer than 5% of
// their distance apart count as level (the paper's SOFT_Z_EXTENT, made relative so that one
// value fits any scene's scale).
static const float kSoftDepth = 0.05;

float distanceAt(int2 p) { return pc.depth.y / max(depthTex.Load(int3(p, 0)) + pc.depth.x, 1e-20); }  // the sky: far
float inFront(float zy, float zx) { return saturate(1.0 - (zy - zx) / (kSoftDepth * min(zx, zy))); }  // 1: Y no farther than X
float cone(float d, float v) { return saturate(1.0 - d / v); }
// The share of pixel Y, d pixels away, that a blur of half-length v reaches: the paper's cylinder
// (1 - smoothstep(0.95v, 1.05v, d)) with an edge one pixel wide, so that a motion between whole
// pixels reaches the last pixel in part rather than wholly or not at all (at 2.2 px the paper's
// edge added 6% to a rendered bar's light in MotionBlur.TheRendererBlursABoxMovingAcrossTheScreen).
float cylinder(float d, float v) { return saturate(v - d + 0.5); }
float speedAt(int2 p) { return max(length(halfMotion(velocityTex.Load(int3(p, 0)))), 0.5); }  // |V|, at least ½ px (the paper)

struct Gather {
    float cover;     // the share of the exposure that taps in front of (or level with) X cover it
    float3 covered;  // their light, weighted by it
    float behindWeight;
    float3 behind;  // the background taps, cone-weighted
};

void addTap(inout Gather g, int2 x, int2 y, float zx, float vx, float h) {
    float3 c = colour.Load(int3(y, 0)).rgb;
    float vy = speedAt(y), zy = distanceAt(y), d = length(float2(y - x));
    float reaches = inFront(zy, zx) * cylinder(d, vy);
    float w = h * reaches / (2.0 * vy);
    g.cover += w;
    g.covered += w * c;
    float wb = inFront(zx, zy) * cone(d, vx) * (1.0 - reaches);  // what covers X is not what X uncovers
    g.behindWeight += wb;
    g.behind += wb * c;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 x = int2(id.xy);
    float4 cx = colour.Load(int3(x, 0));
    float2 vn = neighbours.Load(int3(id.xy / pc.tileSize, 0));
    float ln = length(vn);
    if (ln <= 0.5 + 1e-3) {  // nothing near moves by a pixel: unchanged
        output[x] = cx;
        return;
    }
    float vx = speedAt(x), zx = distanceAt(x);
    // n taps a side at 0.5 + (k + jitter)·h pixels from X's centre, k < n: they reach the far
    // edge of the pixel |Vn| away, and X's own pixel is the centre's.
    uint n = max((pc.samples - 1u) / 2u, 1u);
    float h = ln / float(n), u = jitter(id.xy, pc.frame);
    float2 dir = vn / ln, centre = float2(x) + 0.5;
    Gather g = (Gather)0;
    for (uint k = 0; k < n; ++k) {
        float s = 0.5 + (float(k) + u) * h, t = 0.5 + (float(k) + 1.0 - u) * h;  // mirrored jitter on the other side
        addTap(g, x, clamp(int2(floor(centre + dir * s)), 0, int2(pc.size) - 1), zx, vx, h);
        addTap(g, x, clamp(int2(floor(centre - dir * t)), 0, int2(pc.size) - 1), zx, vx, h);
    }
    float3 r;
    if (g.cover >= 1.0) {
        r = g.covered / g.cover;  // covered all the exposure: normalise
    } else {
        float own = min(0.5 / vx, 1.0 - g.cover);
        float3 behind = g.behindWeight > 0.0 ? g.behind / g.behindWeight : cx.rgb;
        r = g.covered + own * cx.rgb + (1.0 - g.cover - own) * behind;
    }
    output[x] = float4(r, cx.a);
}
