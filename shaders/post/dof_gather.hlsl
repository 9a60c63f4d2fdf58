// Depth of field, gather variant (post/dof.h), at half resolution: rings of taps over the disk
// (or polygon, with blades) of the tile's radius; each tap adds its colour where its own circle
// of confusion reaches the centre (scatter as gather), weighted by the tap's share of the disk's
// area over its circle's area, so a region of one radius sums to 1. Far taps reach only as far
// as the centre's own circle (Jimenez 2014: nearer far pixels occlude the farther ones, and an
// in-focus centre gathers no background); near taps reach with their own circle, over anything.
// Out: far and near layers, premultiplied colour and coverage.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> prefiltered;  // half resolution: rgb, a: circle of confusion
BIND(1) Texture2D<float4> tileTex;      // dilated tiles: x the radius to gather over
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> outFar;
BIND(4) RWTexture2D<float4> outNear;

#include "post/dof_common.hlsli"

static const float kPi = 3.14159265;

// The aperture's outline at angle θ as a fraction of its circumradius: 1 for a round one; for
// n blades the regular polygon's distance from its centre at that angle.
float aperture(float theta) {
    float n = pc.lens.w;
    if (n < 3.0) return 1.0;
    float sector = 2.0 * kPi / n;
    float a = theta - pc.bladeRotation;
    a = a - sector * floor(a / sector) - 0.5 * sector;
    return cos(0.5 * sector) / cos(a);
}

// Whether a circle of radius r reaches a centre d away (half-resolution pixels), with an edge a
// texel wide. (An edge of one full-resolution pixel measured worse: 13.2 px for a 12 px circle
// in Dof.AnOutOfFocusPointSpreads…, where this gives 12.6, the taps being whole texels.)
float reaches(float r, float d) { return saturate(r - d + 0.5); }

struct Layers {
    float4 far, near;
};

// One tap `o` half-resolution pixels from the centre; `centreFar`: the centre's far radius.
void addTap(inout Layers l, float2 centre, float2 o, float centreFar, float areaShare) {
    // The nearest texel, not a bilinear mix: a mix of an in-focus texel and a far one would carry
    // the in-focus colour with a far circle onto the background.
    int2 at = clamp(int2(floor(centre + o)), int2(0, 0), int2(pc.outSize) - 1);
    float4 s = prefiltered.Load(int3(at, 0));
    float rs = max(pc.resolution * abs(s.a), 0.5);  // its circle, in the gather's pixels
    float d = length(o);
    float w = areaShare / (rs * rs);
    l.far += farWeight(s.a) * reaches(min(rs, centreFar), d) * w * float4(s.rgb, 1.0);
    l.near += nearWeight(s.a) * reaches(rs, d) * w * float4(s.rgb, 1.0);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    float2 centre = float2(id.xy) + 0.5;
    float4 c = prefiltered.Load(int3(id.xy, 0));
    uint2 tile = min(uint2(float2(id.xy) / pc.resolution) / DOF_TILE, pc.tiles - 1u);
    float R = pc.resolution * tileTex.Load(int3(tile, 0)).r;  // the gather's pixels
    if (R < 0.5) {  // nothing reaches here from beyond the texel
        outFar[id.xy] = farWeight(c.a) * float4(c.rgb, 1.0);
        outNear[id.xy] = nearWeight(c.a) * float4(c.rgb, 1.0);
        return;
    }
    const uint rings = pc.rings;
    const float taps = float(1u + 4u * rings * (rings + 1u));
    const float areaShare = R * R / taps;  // (πR²/taps) / π
    const float centreFar = max(pc.resolution * c.a, 0.5);
    Layers l;
    l.far = 0.0;
    l.near = 0.0;
    addTap(l, centre, 0.0, centreFar, areaShare);
    for (uint k = 1u; k <= rings; ++k) {
        uint n = 8u * k;
        // Ring k stands for the annulus between k ± ½ of rings + ½: with 8k taps each tap (and the
        // centre's) stands for the same area, and the rings fill the disk of radius R exactly.
        float rho = R * float(k) / (float(rings) + 0.5);
        for (uint j = 0u; j < n; ++j) {
            float theta = 2.0 * kPi * (float(j) + 0.5 * float(k & 1u)) / float(n);
            addTap(l, centre, rho * aperture(theta) * float2(cos(theta), sin(theta)), centreFar, areaShare);
        }
    }
    outFar[id.xy] = l.far;
    outNear[id.xy] = l.near;
}
