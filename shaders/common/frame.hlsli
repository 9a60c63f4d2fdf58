// Constants and helpers shared by the scene passes. Matrices are uploaded from glm (column-major)
// and used as mul(M, v).
#ifndef AFTERGLOW_FRAME_HLSLI
#define AFTERGLOW_FRAME_HLSLI

#define BIND(n) [[vk::binding(n, 0)]]
static const float PI = 3.14159265358979;

struct FrameConstants {
    float4x4 view;
    float4x4 proj;
    float4x4 viewProj;
    float4x4 invView;
    float4x4 invProj;
    float4x4 shadowFromView;   // view space -> shadow map clip space
    float4 viewport;           // width, height, 1/width, 1/height (of the pass's output)
    float4 cameraPosWorld;
    float4 ambient;            // rgb: constant ambient (the seed's 0.2); a: exposure multiplier
    float4 envParams;          // x intensity, y rotation (radians), z mip count, w flags
    float4 envColor;           // uniform sky radiance when there is no map
    float4 shadowParams;       // x bias, y PCF radius (texels), z 1/size, w shadowed light index or -1
    uint4 counts;              // x lights, y MSAA samples, z SSAA factor
    float4 sh[9];              // irradiance as 9 spherical-harmonic coefficients (rgb)
};

static const uint ENV_BACKGROUND = 1, ENV_IBL = 2, ENV_HAS_MAP = 4;

struct InstanceData {
    float4x4 modelView;
    float4x4 normalView;       // inverse transpose of modelView's 3x3 (in a 4x4)
    float4x4 modelViewProj;
};

static const uint MAT_BLINN_PHONG = 1, MAT_ALPHA_MASK = 2, MAT_DOUBLE_SIDED = 4;

struct MaterialData {
    float4 baseColor;
    float4 emissive;           // rgb radiance
    float4 params;             // roughness, metallic, specular (Ks), shininess (Ns)
    float4 params2;            // reflectivity, alpha cutoff, flags (as float), unused
};

struct LightData {
    float4 positionView;       // xyz position (view space), w type: 0 directional, 1 point, 2 spot
    float4 directionView;      // xyz direction the light shines (view space), w range (0 = none)
    float4 color;              // rgb colour * intensity, w 1 = inverse-square falloff
    float4 cone;               // x cos(outer), y cos(inner)
};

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

float luminance(float3 c) { return dot(c, float3(0.2126, 0.7152, 0.0722)); }

// Display encoding, IEC 61966-2-1 (sRGB), of values clamped to [0, 1].
float3 srgbEncode(float3 c) {
    c = saturate(c);
    float3 lo = c * 12.92, hi = 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return float3(c.r <= 0.0031308 ? lo.r : hi.r, c.g <= 0.0031308 ? lo.g : hi.g, c.b <= 0.0031308 ? lo.b : hi.b);
}

// Equirectangular lookup: +Y up; u grows with the angle from -Z toward +X.
float2 equirectUV(float3 d, float rotation) {
    float phi = atan2(d.x, -d.z) + rotation;
    float u = phi / (2.0 * PI) + 0.5;
    float v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    return float2(u - floor(u), v);
}

#endif
