// Shading models: the thesis's Blinn-Phong and metallic-roughness GGX (Karis 2013, "Real Shading
// in Unreal Engine 4"; height-correlated Smith visibility from Heitz 2014).
#ifndef AFTERGLOW_BRDF_HLSLI
#define AFTERGLOW_BRDF_HLSLI
#include "common/frame.hlsli"

float D_GGX(float NoH, float a) {
    float a2 = a * a;
    float d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

float V_SmithGGXCorrelated(float NoV, float NoL, float a) {
    float a2 = a * a;
    float gv = NoL * sqrt(NoV * NoV * (1.0 - a2) + a2);
    float gl = NoV * sqrt(NoL * NoL * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

float3 F_Schlick(float3 f0, float VoH) { return f0 + (1.0 - f0) * pow(1.0 - VoH, 5.0); }

// A GGX half vector about +z (the normal's frame) for the uniform pair u, drawn with density
// D(h)(n·h) by inverting its CDF: u.x turns it about the normal, u.y sets cos θh. The IBL
// prefilter and SSR's stochastic rays draw with it.
float3 ggxHalfVector(float a, float2 u) {
    float cosH = sqrt((1.0 - u.y) / (1.0 + (a * a - 1.0) * u.y)), sinH = sqrt(1.0 - cosH * cosH);
    float ph = 2.0 * PI * u.x;
    return float3(sinH * cos(ph), sinH * sin(ph), cosH);
}

// v (given about +z) in a frame about unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited").
float3 toFrame(float3 n, float3 v) {
    float sgn = n.z >= 0.0 ? 1.0 : -1.0, a = -1.0 / (sgn + n.z), b = n.x * n.y * a;
    float3 t = float3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x), s = float3(b, sgn + n.y * n.y * a, -n.y);
    return t * v.x + s * v.y + n * v.z;
}

// The base-2 radical inverse of i (van der Corput): the second coordinate of a Hammersley set.
float radicalInverse(uint i) { return float(reversebits(i)) * 2.3283064365386963e-10; }

// Outgoing radiance for one light of incident radiance `radiance` from direction L.
float3 shadeGGX(float3 N, float3 V, float3 L, float3 albedo, float roughness, float metallic, float3 radiance) {
    float NoL = saturate(dot(N, L));
    if (NoL <= 0.0) return 0.0;
    float3 H = normalize(L + V);
    float NoV = max(dot(N, V), 1e-4), NoH = saturate(dot(N, H)), VoH = saturate(dot(V, H));
    float a = max(roughness * roughness, 2e-3);
    float3 f0 = lerp(0.04, albedo, metallic);
    float3 F = F_Schlick(f0, VoH);
    float3 spec = D_GGX(NoH, a) * V_SmithGGXCorrelated(NoV, NoL, a) * F;
    float3 kd = (1.0 - F) * (1.0 - metallic);
    return (kd * albedo / PI + spec) * radiance * NoL;
}

// The thesis's Blinn-Phong: texel * diffuse term plus a white (light-coloured) specular term,
// pow(max(dot(N, H), 0), shininess), scaled by the specular strength.
float3 shadeBlinnPhong(float3 N, float3 V, float3 L, float3 albedo, float ks, float shininess, float3 radiance) {
    float NoL = dot(N, L);
    if (NoL <= 0.0) return 0.0;
    float3 H = normalize(L + V);
    float spec = pow(max(dot(N, H), 0.0), shininess);
    return (albedo * NoL + ks * spec) * radiance;
}

// Split-sum environment BRDF, analytic fit (Karis 2014, "Physically Based Shading on Mobile").
float3 envBRDFApprox(float3 f0, float roughness, float NoV) {
    const float4 c0 = float4(-1.0, -0.0275, -0.572, 0.022);
    const float4 c1 = float4(1.0, 0.0425, 1.04, -0.04);
    float4 r = roughness * c0 + c1;
    float a004 = min(r.x * r.x, exp2(-9.28 * NoV)) * r.x + r.y;
    float2 AB = float2(-1.04, 1.04) * a004 + r.zw;
    return f0 * AB.x + AB.y;
}

// Irradiance from 9 SH coefficients (Ramamoorthi & Hanrahan 2001), world-space normal.
float3 shIrradiance(float4 sh[9], float3 n) {
    const float c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708;
    return max(0.0,
        c4 * sh[0].rgb + 2.0 * c2 * (sh[3].rgb * n.x + sh[1].rgb * n.y + sh[2].rgb * n.z)
        + c3 * sh[6].rgb * n.z * n.z - c5 * sh[6].rgb
        + 2.0 * c1 * (sh[4].rgb * n.x * n.y + sh[7].rgb * n.x * n.z + sh[5].rgb * n.y * n.z)
        + c1 * sh[8].rgb * (n.x * n.x - n.y * n.y));
}

// Lagarde & de Rousiers 2014 ("Moving Frostbite to PBR", specular occlusion from ambient
// occlusion), with alpha = roughness^2: what the IBL specular is multiplied by, from the
// visibility of the diffuse ambient. 1 when the visibility is 1.
float specularOcclusion(float NoV, float visibility, float alpha) {
    return saturate(pow(NoV + visibility, exp2(-16.0 * alpha - 1.0)) - 1.0 + visibility);
}

#endif
