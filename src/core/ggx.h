#pragma once
// The GGX microfacet model on the CPU, as shaders/common/brdf.hlsli has it (Karis 2013's
// D; Heitz 2014's height-correlated Smith visibility), and the low-discrepancy points and GGX
// normals with which the DFG table (render/specular_ibl.cpp) and the Embree reference
// (analysis/raytrace.cpp) sample it. T is float or double, as each caller needs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace afterglow {

// The half-angle tangent per α (α = roughness²) of the cone a glossy reflection blurs over (SSR's
// cone trace, the planar reflection's resolve): half of GGX's half vectors lie within tan θh = α
// of the normal (the CDF tan²θh = α²ξ/(1−ξ) at ξ = ½), and the reflected direction turns twice
// as far.
inline constexpr float kGlossyConeSlope = 2.0f;

template <class T>
T ggxD(T NoH, T a) {
    T a2 = a * a, d = NoH * NoH * (a2 - 1) + 1;
    return a2 / (T(3.14159265358979323846) * d * d);
}

template <class T>
T smithVisibility(T NoV, T NoL, T a) {
    T a2 = a * a;
    T gv = NoL * std::sqrt(NoV * NoV * (1 - a2) + a2), gl = NoV * std::sqrt(NoL * NoL * (1 - a2) + a2);
    return T(0.5) / std::max(gv + gl, T(1e-7));
}

// A normal about +z drawn from D(h)(n·h) for the uniform point u (its cosine from u.y, its
// azimuth 2π u.x).
template <class T>
glm::vec<3, T> ggxHalfVector(glm::vec<2, T> u, T a) {
    T a2 = a * a, cosH = std::sqrt((1 - u.y) / (1 + (a2 - 1) * u.y)), sinH = std::sqrt(1 - cosH * cosH);
    T phi = T(2 * 3.14159265358979323846) * u.x;
    return {sinH * std::cos(phi), sinH * std::sin(phi), cosH};
}

// The Hammersley set of n points in [0,1)^2: (i + 1/2) / n beside the base-2 radical inverse of i.
inline std::vector<glm::vec2> hammersley(int n) {
    std::vector<glm::vec2> pts(static_cast<size_t>(n));
    for (uint32_t i = 0; i < uint32_t(n); ++i) {
        uint32_t b = i;
        b = (b << 16u) | (b >> 16u);
        b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
        b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
        b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
        b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
        pts[i] = {(float(i) + 0.5f) / float(n), float(b >> 8u) * 0x1p-24f};
    }
    return pts;
}

}  // namespace afterglow
