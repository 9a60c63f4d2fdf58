// Per-pixel noise for sample sets that neighbours share: SSR's rays, its march jitter and the
// planar reflection's resolve.
#ifndef AFTERGLOW_NOISE_HLSLI
#define AFTERGLOW_NOISE_HLSLI

// Interleaved gradient noise (Jimenez 2014, "Next Generation Post Processing in Call of Duty:
// Advanced Warfare"): neighbouring pixels get values far apart, so a 3×3 block covers [0, 1).
float interleavedGradientNoise(uint2 pixel) {
    return frac(52.9829189 * frac(dot(float2(pixel), float2(0.06711056, 0.00583715))));
}

// A hash of the pixel in [0, 1], uncorrelated with the gradient noise.
float pixelHash(uint2 p) {
    uint h = p.x * 1973u + p.y * 9277u + 26699u;
    h = (h << 13) ^ h;
    return float((h * (h * h * 15731u + 789221u) + 1376312589u) & 0x7fffffffu) / 2147483647.0;
}

// This pixel's shift of a 2D sample set (Cranley-Patterson rotation), the gradient noise on one
// axis and the hash on the other, so that neighbours' samples fill each other's gaps (one set for
// every pixel draws a bright source as that many sharp copies); `turn` moves it each frame while
// frames accumulate.
float2 pixelSampleShift(uint2 pixel, float2 turn) {
    return frac(float2(interleavedGradientNoise(pixel), pixelHash(pixel)) + turn);
}

#endif
