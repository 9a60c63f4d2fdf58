// Film grain, a step of the fused per-pixel pass (post/film_grain.h). params[at]: intensity, size,
// response, colored; params[at + 1]: animated, seed.

// PCG3D (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering", JCGT 9(3)).
uint3 grainHash(uint3 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
    return v;
}

// Zero mean, unit variance: three uniforms summed (nearly Gaussian, within ±3).
float grainGaussian(int2 cell, uint layer) {
    float3 u = float3(grainHash(uint3(asuint(cell.x), asuint(cell.y), layer)) >> 8u) / 16777216.0;
    return (u.x + u.y + u.z - 1.5) * 2.0;
}

// Value noise over cells of `size` pixels, smoothly interpolated and rescaled so its variance is
// 1 everywhere (interpolating lowers it between cell corners, which would draw the lattice).
float grainNoise(float2 xy, float size, uint layer) {
    float2 g = xy / size;
    int2 i = int2(floor(g));
    float2 f = g - floor(g);
    f = f * f * (3.0 - 2.0 * f);
    float4 w = float4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
    float4 n = float4(grainGaussian(i, layer), grainGaussian(i + int2(1, 0), layer), grainGaussian(i + int2(0, 1), layer),
                      grainGaussian(i + int2(1, 1), layer));
    return dot(w, n) / sqrt(dot(w, w));
}

float3 filmGrain(float3 c, Pixel p, uint at) {
    float4 g = params[at];
    float4 h = params[at + 1];
    uint layer = (h.x > 0.5 ? p.frame : 0u) * 3u + uint(h.y) * 0x9E3779B9u;
    float luma = luminance(saturate(c));
    float amount = g.x * lerp(1.0, 4.0 * luma * (1.0 - luma), g.z);
    float2 xy = float2(p.xy);  // size 1: one value per pixel
    float3 n = grainNoise(xy, g.y, layer).xxx;
    if (g.w > 0.5) n = float3(n.x, grainNoise(xy, g.y, layer + 1u), grainNoise(xy, g.y, layer + 2u));
    return c + amount * n;
}
