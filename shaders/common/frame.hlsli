// Constants and helpers shared by the scene passes. Matrices are uploaded from glm (column-major)
// and used as mul(M, v).
#ifndef AFTERGLOW_FRAME_HLSLI
#define AFTERGLOW_FRAME_HLSLI

#define BIND(n) [[vk::binding(n, 0)]]
static const float PI = 3.14159265358979;

#include "common/scene_data.hlsli"

// Octahedral normal encoding (Cigolle et al. 2014, "A Survey of Efficient Representations for
// Independent Unit Vectors"), to two signed components.
float2 signNotZero(float2 v) { return float2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0); }
float2 octWrap(float2 v) { return (1.0 - abs(v.yx)) * signNotZero(v); }
float2 encodeNormal(float3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    return n.z >= 0.0 ? n.xy : octWrap(n.xy);
}
float3 decodeNormal(float2 e) {
    float3 n = float3(e.x, e.y, 1.0 - abs(e.x) - abs(e.y));
    float t = saturate(-n.z);
    n.xy -= signNotZero(n.xy) * t;
    return normalize(n);
}

// View-space position of a pixel centre from its reversed-Z depth.
float3 viewPosition(float4x4 invProj, float2 uv, float depth) {
    float4 clip = float4(uv * 2.0 - 1.0, depth, 1.0);
    float4 v = mul(invProj, clip);
    return v.xyz / v.w;
}

// Texture coordinates of a clip-space position (uv = ndc·0.5 + 0.5, as viewPosition inverts).
float2 clipToUv(float4 clip) { return clip.xy / clip.w * 0.5 + 0.5; }

// The motion of a point at infinity seen at `uv` (the sky): only the camera's rotation moves it.
// The direction through the pixel comes from this frame's jittered projection, as a drawn
// surface's position does; it is projected without the jitter now and in the previous frame.
// (The frame's matrices are passed one by one: glslang's HLSL cannot pass a cbuffer struct.)
float2 skyVelocity(float4x4 invProj, float4x4 invView, float4x4 viewProjUnjittered, float4x4 prevViewProjUnjittered, float2 uv) {
    float3 dirView = viewPosition(invProj, uv, 1.0);  // any depth: only the direction counts
    float4 dirWorld = float4(mul((float3x3)invView, dirView), 0.0);
    return clipToUv(mul(viewProjUnjittered, dirWorld)) - clipToUv(mul(prevViewProjUnjittered, dirWorld));
}

float luminance(float3 c) { return dot(c, float3(0.2126, 0.7152, 0.0722)); }

// Display encoding, IEC 61966-2-1 (sRGB), of values clamped to [0, 1].
float3 srgbEncode(float3 c) {
    c = saturate(c);
    float3 lo = c * 12.92, hi = 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return float3(c.r <= 0.0031308 ? lo.r : hi.r, c.g <= 0.0031308 ? lo.g : hi.g, c.b <= 0.0031308 ? lo.b : hi.b);
}

// Its inverse: linear values of display-encoded ones in [0, 1].
float3 srgbDecode(float3 e) {
    e = saturate(e);
    float3 lo = e / 12.92, hi = pow((e + 0.055) / 1.055, 2.4);
    return float3(e.r <= 0.04045 ? lo.r : hi.r, e.g <= 0.04045 ? lo.g : hi.g, e.b <= 0.04045 ? lo.b : hi.b);
}

// Equirectangular lookup: +Y up; u grows with the angle from -Z toward +X.
float2 equirectUV(float3 d, float rotation) {
    float phi = atan2(d.x, -d.z) + rotation;
    float u = phi / (2.0 * PI) + 0.5;
    float v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    return float2(u - floor(u), v);
}

// The mip of the environment's specular chain for `roughness`: mip m holds roughness m/(mips-1)
// (render/specular_ibl.h; the box chain is read the same way).
float specularLod(float roughness, float mips) { return roughness * (mips - 1.0); }

// The environment's radiance toward world direction d at mip `lod`: the equirectangular map, or
// the uniform sky colour when there is none. Lighting and SSR's miss both use it.
float3 skyRadiance(Texture2D<float4> map, SamplerState s, bool hasMap, float3 dirWorld, float intensity, float rotation,
                   float3 color, float lod) {
    if (!hasMap) return color * intensity;
    return map.SampleLevel(s, equirectUV(dirWorld, rotation), lod).rgb * intensity;
}

// The environment of a frame's FrameConstants (envParams: intensity, rotation, specular mips,
// flags; envColor: the uniform sky) toward world direction d at mip `lod`: lighting's and the
// planar resolve's.
float3 frameSky(Texture2D<float4> map, SamplerState s, float4 envParams, float3 envColor, float3 dirWorld, float lod) {
    return skyRadiance(map, s, (uint(envParams.w) & ENV_HAS_MAP) != 0, dirWorld, envParams.x, envParams.y, envColor, lod);
}

// The weight of a sample in an HDR resolve (MSAA edges, SSAA): 1/(1+max(rgb)), so that one very
// bright sample does not take over an edge pixel.
float resolveWeight(float3 c) { return 1.0 / (1.0 + max(c.r, max(c.g, c.b))); }

// The space TAA blends, bounds and keeps its history in (Karis 2014): c scaled by that weight,
// below 1 whatever c's brightness, and its inverse.
float3 toWeighted(float3 c) { return c * resolveWeight(c); }
float3 fromWeighted(float3 c) { return c / max(1.0 - max(c.r, max(c.g, c.b)), 1e-4); }

#endif
