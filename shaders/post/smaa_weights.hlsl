// SMAA, pass 2 of 3: blending weights (Jimenez et al. 2012, "SMAA: Enhanced Subpixel
// Morphological Antialiasing", sections 3.2–3.4). For each pixel with a top edge (G) or a left
// edge (R) from pass 1, the line of edges through it is followed both ways to its ends; the
// crossing edges found there (which way the silhouette steps) and the two distances index the
// area texture, which holds how much of the pixel the revectorised silhouette covers on each
// side: R, G for the top edge, B, A for the left edge. Before the orthogonal search, diagonal
// lines (staircases of one-pixel steps) are followed and take priority; corners that are really
// sharp keep part of their shape (corner rounding). SMAA 1x: subsample offset 0 everywhere.
//
// The orthogonal searches read four edges per fetch, 2 pixels a step, through bilinear
// filtering placed between texels (the paper's "bilinear filtering to fetch two values at once");
// the search texture turns the last fetch into how much of that step counted. The reference
// computes the sample positions in its vertex shader; a compute pass computes them here.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> edgesTex;
BIND(1) Texture2D<float4> areaTex;
BIND(2) Texture2D<float4> searchTex;
BIND(3) SamplerState linearClamp;  // the edges' four-at-once reads, the area texture
BIND(4) RWTexture2D<float4> weights;

#include "post/smaa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<SmaaWeightsPush> pc;

static const float2 kAreaTexSize = float2(160.0, 560.0);
static const float kAreaOrthoCell = 16.0, kAreaDiagCell = 20.0;

float2 texel() { return 1.0 / float2(pc.size); }
// Edges between texels, bilinearly mixed (the searches' four-at-once reads).
float2 edgesAt(float2 uv) { return edgesTex.SampleLevel(linearClamp, uv, 0).rg; }
// One pixel's edges, exactly; the border repeated as clamp-to-edge sampling would.
float2 edgesOf(int2 p) { return edgesTex.Load(int3(clamp(p, int2(0, 0), int2(pc.size) - 1), 0)).rg; }

// ---- Diagonal lines -------------------------------------------------------------------------

// The two edges a diagonal step needs at pixel q: along "/" q's own left and top edges; along
// "\" (`backslash`) q's right edge (its right neighbour's left) and its top edge.
float2 diagonalEdges(int2 q, bool backslash) { return backslash ? float2(edgesOf(q + int2(1, 0)).r, edgesOf(q).g) : edgesOf(q); }

// Walks from p along `dir` one pixel a step while both edges of the step are set, visiting at
// most maxSearchStepsDiag pixels. Returns (n, open): it stopped at pixel n + 1 along `dir`, the
// first without both edges or, with open = 1, the last it may visit (the line goes on: its end
// is not known). `last`: the edges of the pixel it stopped at.
float2 searchDiagonal(int2 p, int2 dir, bool backslash, out float2 last) {
    last = float2(0.0, 0.0);
    int n = -1;
    bool going = true;
    while (going && n < int(pc.maxSearchStepsDiag) - 1) {
        ++n;
        last = diagonalEdges(p + (n + 1) * dir, backslash);
        going = last.x > 0.5 && last.y > 0.5;
    }
    return float2(float(n), going ? 1.0 : 0.0);
}

// The diagonal part of the area texture: exact texels (distances are whole pixels here).
float2 diagonalArea(float2 dist, float2 codes) {
    int2 t = int2(5.0 * kAreaOrthoCell + kAreaDiagCell * codes.x + min(dist.x, kAreaDiagCell - 1.0),
                  kAreaDiagCell * codes.y + min(dist.y, kAreaDiagCell - 1.0));
    return areaTex.Load(int3(t, 0)).rg;
}

// Crossing codes at a diagonal's ends, 2 × one edge + the other (the area texture's cells);
// none where the walk hit its limit (`open`), as the end was not seen.
float2 crossingCodes(float4 c, float2 open) { return (2.0 * c.xz + c.yw) * (1.0 - step(0.9, open)); }

// "/": toward the bottom left (only if this pixel also has a left edge) and the top right.
float2 slashWeights(int2 p, float2 e) {
    float2 last;
    float4 d = float4(0.0, 0.0, 0.0, 0.0);  // .xy pixels toward each end, .zw end not seen
    if (e.r > 0.0) {
        d.xz = searchDiagonal(p, int2(-1, 1), false, last);
        d.x += float(last.y > 0.5);
    }
    d.yw = searchDiagonal(p, int2(1, -1), false, last);
    if (d.x + d.y <= 2.0) return float2(0.0, 0.0);  // shorter than 4 pixels: not a diagonal
    int2 a = p + int2(float2(-d.x, d.x)), b = p + int2(float2(d.y, -d.y));
    float4 c = float4(edgesOf(a + int2(-1, 0)).g, edgesOf(a).r, edgesOf(b + int2(1, 0)).g, edgesOf(b + int2(1, -1)).r);
    return diagonalArea(d.xy, crossingCodes(c, d.zw));
}

// "\": toward the top left and (only if this pixel also has a right edge) the bottom right.
float2 backslashWeights(int2 p) {
    float2 last;
    float4 d = float4(0.0, 0.0, 0.0, 0.0);
    d.xz = searchDiagonal(p, int2(-1, -1), true, last);
    if (edgesOf(p + int2(1, 0)).r > 0.0) {
        d.yw = searchDiagonal(p, int2(1, 1), true, last);
        d.y += float(last.y > 0.5);
    }
    if (d.x + d.y <= 2.0) return float2(0.0, 0.0);
    int2 a = p - int2(d.xx), b = p + int2(d.yy);
    float4 c = float4(edgesOf(a + int2(-1, 0)).g, edgesOf(a + int2(0, -1)).r, edgesOf(b + int2(1, 0)).g, edgesOf(b + int2(1, 0)).r);
    return diagonalArea(d.xy, crossingCodes(c, d.zw)).gr;  // mirrored: the sides swap
}

// ---- Orthogonal lines -----------------------------------------------------------------------

// How many pixels (0, 1, 2) of a search's last 2-pixel step belonged to the line, from that
// step's fetch `e` (R: crossing edges, G: edges along the line): the search texture, whose
// 66 × 33 table has x = 32 e.r (+ 33 for the rightward half) and y = 32 e.g, stored cropped to
// 64 × 16 and upside down (row 32 − y), 127 × the count. 32 e is a whole number (the fetch's
// weights are multiples of 1/32); rounding it reads the texel exactly, where a filtered read at
// the texel's centre (the reference's) picks up a neighbour when the filtering is not exact:
// lavapipe's 8-bit weights moved the line's ends by a tenth of a pixel.
float searchTextureAt(float2 e, float rightward) {
    int2 t = int2(round(32.0 * e.r) + 33.0 * rightward, 32.0 - round(32.0 * e.g));
    return searchTex.Load(int3(min(t, int2(63, 15)), 0)).r;  // beyond: the table's zeros
}

// The searches fetch a quarter pixel toward the far column and an eighth toward the other row,
// so that the four edges of each fetch weigh 1, 3, 7 and 21 thirty-seconds: the line goes on
// while both edges of the line's row are set (> 26.5/32) and no crossing edge is seen. They
// return the uv of the line's last pixel: one past the last fetch's near column, less what the
// search texture says that fetch still covered (3.25 also undoes the quarter-pixel start and the
// step taken after the last fetch).
float searchLeft(float2 uv) {
    float2 t = uv + float2(-0.25, -0.125) * texel(), e = float2(0.0, 1.0);
    for (uint i = 0; i < pc.maxSearchSteps && e.g > 0.8281 && e.r == 0.0; ++i, t.x -= 2.0 * texel().x) e = edgesAt(t);
    return t.x + (3.25 - (255.0 / 127.0) * searchTextureAt(e, 0.0)) * texel().x;
}
float searchRight(float2 uv) {
    float2 t = uv + float2(1.25, -0.125) * texel(), e = float2(0.0, 1.0);
    for (uint i = 0; i < pc.maxSearchSteps && e.g > 0.8281 && e.r == 0.0; ++i, t.x += 2.0 * texel().x) e = edgesAt(t);
    return t.x - (3.25 - (255.0 / 127.0) * searchTextureAt(e, 1.0)) * texel().x;
}
float searchUp(float2 uv) {
    float2 t = uv + float2(-0.125, -0.25) * texel(), e = float2(1.0, 0.0);
    for (uint i = 0; i < pc.maxSearchSteps && e.r > 0.8281 && e.g == 0.0; ++i, t.y -= 2.0 * texel().y) e = edgesAt(t);
    return t.y + (3.25 - (255.0 / 127.0) * searchTextureAt(e.gr, 0.0)) * texel().y;
}
float searchDown(float2 uv) {
    float2 t = uv + float2(-0.125, 1.25) * texel(), e = float2(1.0, 0.0);
    for (uint i = 0; i < pc.maxSearchSteps && e.r > 0.8281 && e.g == 0.0; ++i, t.y += 2.0 * texel().y) e = edgesAt(t);
    return t.y - (3.25 - (255.0 / 127.0) * searchTextureAt(e.gr, 1.0)) * texel().y;
}

// The orthogonal part of the area texture for distances `dist` and the crossing fetches e1, e2
// (each 1/4 on the far side of the line, 3/4 on the near one: round(4 e) is the cell). Its
// distances are stored squared, so it is read at sqrt(distance), filtered between texels.
float2 orthogonalArea(float2 dist, float e1, float e2) {
    float2 t = kAreaOrthoCell * round(4.0 * float2(e1, e2)) + min(sqrt(dist), kAreaOrthoCell - 1.0) + 0.5;
    return areaTex.SampleLevel(linearClamp, t / kAreaTexSize, 0).rg;
}

// Corners: where the line's nearer end has a crossing edge that goes on past the step (`turns`:
// one more row or column beyond it, on either side of the line), the end is a real corner, not a
// step of a slope: its blending is kept to cornerRounding of itself, so the corner stays sharp.
// When the pixel is central, both ends are nearer and share the cut.
float2 cornerFactor(float2 d, float4 crossings) {
    float2 nearer = step(d.xy, d.yx);
    float2 rounding = (1.0 - pc.cornerRounding) * nearer / (nearer.x + nearer.y);
    return saturate(1.0 - float2(dot(rounding, crossings.xy), dot(rounding, crossings.zw)));
}

// The weights for the top edge's line through the pixel at uv: R, G.
float2 horizontalWeights(float2 uv) {
    float2 px = texel();
    float left = searchLeft(uv), right = searchRight(uv);
    float2 d = abs(round(float2(left, right) * float(pc.size.x) - uv.x * float(pc.size.x)));
    float rows = uv.y - 0.25 * px.y;  // between the two rows either side of the edge
    float2 w = orthogonalArea(d, edgesAt(float2(left, rows)).r, edgesAt(float2(right + px.x, rows)).r);
    float4 turns = float4(edgesAt(float2(left, uv.y + px.y)).r, edgesAt(float2(right + px.x, uv.y + px.y)).r,
                          edgesAt(float2(left, uv.y - 2.0 * px.y)).r, edgesAt(float2(right + px.x, uv.y - 2.0 * px.y)).r);
    return w * cornerFactor(d, turns);
}

// The weights for the left edge's line: B, A; as horizontalWeights with rows and columns swapped.
float2 verticalWeights(float2 uv) {
    float2 px = texel();
    float up = searchUp(uv), down = searchDown(uv);
    float2 d = abs(round(float2(up, down) * float(pc.size.y) - uv.y * float(pc.size.y)));
    float cols = uv.x - 0.25 * px.x;
    float2 w = orthogonalArea(d, edgesAt(float2(cols, up)).g, edgesAt(float2(cols, down + px.y)).g);
    float4 turns = float4(edgesAt(float2(uv.x + px.x, up)).g, edgesAt(float2(uv.x + px.x, down + px.y)).g,
                          edgesAt(float2(uv.x - 2.0 * px.x, up)).g, edgesAt(float2(uv.x - 2.0 * px.x, down + px.y)).g);
    return w * cornerFactor(d, turns);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 p = int2(id.xy);
    float2 uv = (float2(id.xy) + 0.5) * texel();
    float2 e = edgesOf(p);
    float4 w = float4(0.0, 0.0, 0.0, 0.0);
    if (e.g > 0.0) {  // a top edge
        // A diagonal has both a top and a left (or right) edge: found from the top edge, it
        // takes the place of both orthogonal lines.
        if ((pc.flags & SMAA_DIAGONALS) != 0 && pc.maxSearchStepsDiag > 0) w.rg = slashWeights(p, e) + backslashWeights(p);
        if (w.r + w.g == 0.0) w.rg = horizontalWeights(uv);
        else e.r = 0.0;
    }
    if (e.r > 0.0) w.ba = verticalWeights(uv);  // a left edge
    weights[id.xy] = w;
}
