// Colour grading, a step of the fused per-pixel pass (post/grading.h). params[at..at+2]: the rows
// of mixer × white balance, their w: 2^exposure, contrast, saturation; [at+3]: vibrance,
// tetrahedral; [at+4] lift, [at+5] 1/gamma, [at+6] gain. The LUT image (GRADING_LUT_BINDING):
// texel (r, g + N·b) is entry (r, g, b), the last row the domain's minimum and maximum; 1×1: none.
BIND(GRADING_LUT_BINDING) Texture2D<float4> gradingLut;

float3 gradingLutAt(int3 i, int n) { return gradingLut.Load(int3(i.x, i.y + n * i.z, 0)).rgb; }

// Trilinear, or tetrahedral: the lattice cell split along its black-white diagonal into six
// tetrahedra, four entries per lookup (Kasson et al. 1995).
float3 gradingLutSample(float3 c, int n, bool tetrahedral) {
    float3 lo = gradingLut.Load(int3(0, n * n, 0)).rgb, hi = gradingLut.Load(int3(1, n * n, 0)).rgb;
    float3 x = saturate((c - lo) / (hi - lo)) * float(n - 1);
    int3 i = min(int3(x), n - 2);
    float3 f = x - float3(i);
    float3 c000 = gradingLutAt(i, n), c111 = gradingLutAt(i + 1, n);
    if (!tetrahedral) {
        float3 c100 = gradingLutAt(i + int3(1, 0, 0), n), c010 = gradingLutAt(i + int3(0, 1, 0), n);
        float3 c110 = gradingLutAt(i + int3(1, 1, 0), n), c001 = gradingLutAt(i + int3(0, 0, 1), n);
        float3 c101 = gradingLutAt(i + int3(1, 0, 1), n), c011 = gradingLutAt(i + int3(0, 1, 1), n);
        float3 z0 = lerp(lerp(c000, c100, f.x), lerp(c010, c110, f.x), f.y);
        float3 z1 = lerp(lerp(c001, c101, f.x), lerp(c011, c111, f.x), f.y);
        return lerp(z0, z1, f.z);
    }
    // The two corners between black and white the tetrahedron passes through, by the order of f.
    int3 a, b;
    float3 w;  // weights of c000 / a, a / b, b / c111 differences: (largest, middle, smallest)
    if (f.x >= f.y && f.y >= f.z) { a = int3(1, 0, 0); b = int3(1, 1, 0); w = f.xyz; }
    else if (f.x >= f.z && f.z >= f.y) { a = int3(1, 0, 0); b = int3(1, 0, 1); w = f.xzy; }
    else if (f.z >= f.x && f.x >= f.y) { a = int3(0, 0, 1); b = int3(1, 0, 1); w = f.zxy; }
    else if (f.z >= f.y && f.y >= f.x) { a = int3(0, 0, 1); b = int3(0, 1, 1); w = f.zyx; }
    else if (f.y >= f.z && f.z >= f.x) { a = int3(0, 1, 0); b = int3(0, 1, 1); w = f.yzx; }
    else { a = int3(0, 1, 0); b = int3(1, 1, 0); w = f.yxz; }
    float3 ca = gradingLutAt(i + a, n), cb = gradingLutAt(i + b, n);
    return (1.0 - w.x) * c000 + (w.x - w.y) * ca + (w.y - w.z) * cb + w.z * c111;
}

float3 grade(float3 encoded, Pixel p, uint at) {
    float4 r0 = params[at], r1 = params[at + 1], r2 = params[at + 2], v = params[at + 3];
    // Linear display light: exposure, white balance and the mixer (one matrix), contrast around
    // mid grey in log2, saturation and vibrance around the luminance.
    float3 c = srgbDecode(encoded) * r0.w;
    c = max(float3(dot(r0.xyz, c), dot(r1.xyz, c), dot(r2.xyz, c)), 0.0);
    c = 0.18 * pow(max(c, 1e-10) / 0.18, r1.w);
    float y = luminance(c);
    float hi = max(c.r, max(c.g, c.b)), lo = min(c.r, min(c.g, c.b));
    float chroma = hi > 0.0 ? (hi - lo) / hi : 0.0;
    c = max(y + (c - y) * r2.w * (1.0 + v.x * (1.0 - chroma)), 0.0);
    // Encoded values: lift raises the blacks, gain scales the whites, gamma bends the middle.
    float3 e = srgbEncode(c);
    float3 lift = params[at + 4].rgb, invGamma = params[at + 5].rgb, gain = params[at + 6].rgb;
    e = pow(saturate(gain * (e + lift * (1.0 - e))), invGamma);
    uint w, h;
    gradingLut.GetDimensions(w, h);
    if (w >= 2) e = gradingLutSample(e, int(w), v.y > 0.5);
    return e;
}
