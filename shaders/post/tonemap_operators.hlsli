// The tone-mapping operators; OPERATOR selects one at compile time (see tonemap.hlsl).
#include "post/tonemap_push.hlsli"  // OPERATOR_*
#ifndef OPERATOR
#define OPERATOR OPERATOR_ACES_FITTED
#endif

float3 acesFitted(float3 c) {
    // sRGB -> ACES AP1-ish input, RRT+ODT fit, back to sRGB (Stephen Hill, BakingLab).
    const float3x3 inMat = float3x3(0.59719, 0.35458, 0.04823,
                                    0.07600, 0.90834, 0.01566,
                                    0.02840, 0.13383, 0.83777);
    const float3x3 outMat = float3x3(1.60475, -0.53108, -0.07367,
                                     -0.10208, 1.10813, -0.00605,
                                     -0.00327, -0.07276, 1.07602);
    float3 v = mul(inMat, c);
    float3 a = v * (v + 0.0245786) - 0.000090537;
    float3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return saturate(mul(outMat, a / b));
}

float3 hableCurve(float3 x) {
    const float A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30;
    return ((x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F)) - E / F;
}

// Benjamin Wrensch, "Minimal AgX Implementation" (iolite engine blog, 2023), with its outset
// matrix (the "punchy"-free default look). Sobotka's AgX (github.com/sobotka/AgX) defines the
// original base transform as a LUT; this is Wrensch's fit of it, and named agx for short.
float3 agx(float3 c) {
    // Inset matrix, log2 encoding over [-12.47393, 4.026069] EV, 6th-order polynomial contrast
    // approximation, outset matrix, then the 2.2 power back to linear.
    const float3x3 inset = float3x3(0.842479062253094, 0.0784335999999992, 0.0792237451477643,
                                    0.0423282422610123, 0.878468636469772, 0.0791661274605434,
                                    0.0423756549057051, 0.0784336, 0.879142973793104);
    const float3x3 outset = float3x3(1.19687900512017, -0.0980208811401368, -0.0990297440797205,
                                     -0.0528968517574562, 1.15190312990417, -0.0989611768448433,
                                     -0.0529716355144438, -0.0980434501171241, 1.15107367264116);
    const float minEv = -12.47393, maxEv = 4.026069;
    float3 x = mul(inset, c);
    x = clamp(log2(max(x, 1e-10)), minEv, maxEv);
    x = (x - minEv) / (maxEv - minEv);
    float3 x2 = x * x, x4 = x2 * x2;
    x = 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232;
    x = mul(outset, x);
    return pow(saturate(x), 2.2);
}

float3 pbrNeutral(float3 c) {
    const float startCompression = 0.8 - 0.04, desaturation = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < startCompression) return c;
    float d = 1.0 - startCompression;
    float newPeak = 1.0 - d * d / (peak + d - startCompression);
    c *= newPeak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
    return lerp(c, newPeak, g);
}

float3 tonemap(float3 c, float k, float white) {
#if OPERATOR == OPERATOR_CLAMP
    return saturate(c);
#elif OPERATOR == OPERATOR_EXPONENTIAL
    return 1.0 - exp(-k * c);
#elif OPERATOR == OPERATOR_REINHARD
    return c / (1.0 + c);
#elif OPERATOR == OPERATOR_REINHARD_EXTENDED
    return c * (1.0 + c / (white * white)) / (1.0 + c);
#elif OPERATOR == OPERATOR_ACES_FITTED
    return acesFitted(c);
#elif OPERATOR == OPERATOR_HABLE
    return hableCurve(2.0 * c) / hableCurve(11.2);
#elif OPERATOR == OPERATOR_AGX
    return agx(c);
#elif OPERATOR == OPERATOR_PBR_NEUTRAL
    return pbrNeutral(c);
#else
#error unknown OPERATOR
#endif
}
