// Lighting (compute): reads the G-buffer and writes HDR colour (RGBA16F).
// Blinn-Phong (the thesis's terms) or metallic-roughness GGX per pixel; directional, point and spot
// lights; PCF-filtered shadow map for one directional light; HDR equirect sky as background and
// image-based ambient (SH irradiance + mip-filtered specular). The ambient and image-based light
// (never the direct light) are multiplied by the scene inputs' visibility (ambient occlusion):
// R for the diffuse part, and the IBL specular by the specular occlusion derived from G.
// With MSAA_SAMPLES > 1 the G-buffer is multisampled: pixels whose samples differ (edges) are
// lit per sample and resolved with weights 1/(1+max(rgb)) so bright edges don't alias; the
// others are lit once. Resolved depth / normal / material are written for the post chain.
// Velocity is written complete for the post chain: the G-buffer's where a surface was drawn (with
// MSAA, the nearest sample's, so an edge pixel moves with its foreground), the sky's motion from
// the camera where nothing was.
#include "common/brdf.hlsli"

#ifndef MSAA_SAMPLES
#define MSAA_SAMPLES 1
#endif
// ALBEDO_ENCODED: the albedo image holds display-encoded values in UNORM (the visibility resolve's).
#ifndef ALBEDO_ENCODED
#define ALBEDO_ENCODED 0
#endif

BIND(0) ConstantBuffer<FrameConstants> frame;
BIND(1) StructuredBuffer<LightData> lights;
#if MSAA_SAMPLES > 1
BIND(2) Texture2DMS<float4> gAlbedo;
BIND(3) Texture2DMS<float2> gNormal;
BIND(4) Texture2DMS<float4> gMaterial;
BIND(5) Texture2DMS<float4> gEmissive;
BIND(6) Texture2DMS<float> gDepth;
#else
BIND(2) Texture2D<float4> gAlbedo;
BIND(3) Texture2D<float2> gNormal;
BIND(4) Texture2D<float4> gMaterial;
BIND(5) Texture2D<float4> gEmissive;
BIND(6) Texture2D<float> gDepth;
#endif
BIND(7) Texture2D<float> shadowMap;
BIND(8) SamplerComparisonState shadowSampler;
BIND(9) Texture2D<float4> envMap;
BIND(10) SamplerState envSampler;
BIND(11) RWTexture2D<float4> outColor;
#if MSAA_SAMPLES > 1
BIND(12) RWTexture2D<float4> outDepth;
BIND(13) RWTexture2D<float4> outNormal;
BIND(14) RWTexture2D<float4> outMaterial;
BIND(15) Texture2DMS<float2> gVelocity;
#else
BIND(15) Texture2D<float2> gVelocity;
#endif
BIND(16) RWTexture2D<float4> outVelocity;
BIND(17) Texture2D<float2> ambientVisibility;  // at the G-buffer's size, or 1×1 of 1 (no AO)
BIND(18) SamplerState pointClamp;
BIND(19) Texture2D<float2> dfgLut;  // (A, B) by (n·v, roughness), render/specular_ibl.h; 1×1 without ENV_DFG_LUT
BIND(20) SamplerState linearClamp;
// What screen-space reflections replace (post/ssr.h, composite = brdf): rgb, the weight the
// environment's specular light got here (the split sum's f0·A + B with its occlusion); a, 1 where
// that light was added (image-based light on a metallic-roughness surface), else 0.
BIND(21) RWTexture2D<float4> outSpecular;

struct Surface {
    float3 albedo;
    float ao;
    float3 n;          // view space
    float4 material;
    float4 emissive;
    float depth;
};

Surface fetch(int2 p, int s) {
    Surface o;
#if MSAA_SAMPLES > 1
    float4 a = gAlbedo.Load(p, s);
    o.n = decodeNormal(gNormal.Load(p, s));
    o.material = gMaterial.Load(p, s);
    o.emissive = gEmissive.Load(p, s);
    o.depth = gDepth.Load(p, s);
#else
    float4 a = gAlbedo.Load(int3(p, 0));
    o.n = decodeNormal(gNormal.Load(int3(p, 0)));
    o.material = gMaterial.Load(int3(p, 0));
    o.emissive = gEmissive.Load(int3(p, 0));
    o.depth = gDepth.Load(int3(p, 0));
#endif
    o.albedo = ALBEDO_ENCODED ? srgbDecode(a.rgb) : a.rgb;
    o.ao = a.a;
    return o;
}

float3 worldDir(float3 viewDir) { return normalize(mul((float3x3)frame.invView, viewDir)); }

float3 sky(float3 dirWorld, float lod) {
    return frameSky(envMap, envSampler, frame.envParams, frame.envColor.rgb, dirWorld, lod);
}

float shadowFactor(float3 posView) {
    float4 c = mul(frame.shadowFromView, float4(posView, 1.0));
    float3 ndc = c.xyz / c.w;
    float2 uv = ndc.xy * 0.5 + 0.5;
    if (any(uv < 0.0) || any(uv > 1.0)) return 1.0;
    int r = int(frame.shadowParams.y);
    float texel = frame.shadowParams.z, ref = ndc.z + frame.shadowParams.x, sum = 0.0;
    for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x)
            sum += shadowMap.SampleCmpLevelZero(shadowSampler, uv + float2(x, y) * texel, ref);
    return sum / float((2 * r + 1) * (2 * r + 1));
}

float3 shade(Surface s, float2 uv, out float4 specularWeight) {
    specularWeight = 0.0;
    if (s.depth <= 0.0) {  // reversed Z: nothing drawn here
        float3 d = worldDir(viewPosition(frame.invProj, uv, 1e-6));
        uint flags = uint(frame.envParams.w);
        return (flags & ENV_BACKGROUND) != 0 ? sky(d, 0.0) : 0.0;
    }
    float3 P = viewPosition(frame.invProj, uv, s.depth);
    float3 V = normalize(-P);
    float3 N = s.n;
    bool phong = s.material.a > 0.5;
    float roughness = s.material.r;
    // Blinn-Phong's exponent from its roughness encoding (see gbuffer.hlsl).
    float shininess = clamp(2.0 / max(roughness * roughness, 1e-4) - 2.0, 1.0, 10000.0);
    float second = s.material.g;  // metallic, or Ks/4

    float3 color = 0.0;
    for (uint i = 0; i < frame.counts.x; ++i) {
        LightData l = lights[i];
        uint type = uint(l.positionView.w);
        float3 L;
        float3 radiance = l.color.rgb;
        if (type == 0) {
            L = -l.directionView.xyz;
            if (int(frame.shadowParams.w) == int(i)) radiance *= shadowFactor(P);
        } else {
            float3 d = l.positionView.xyz - P;
            float dist2 = max(dot(d, d), 1e-8);
            L = d * rsqrt(dist2);
            if (l.color.w > 0.5) radiance /= dist2;  // inverse-square falloff
            float range = l.directionView.w;
            if (range > 0.0) {  // smooth window to zero at the range (Karis 2013)
                float x = dist2 / (range * range);
                float w = saturate(1.0 - x * x);
                radiance *= w * w;
            }
            if (type == 2) radiance *= smoothstep(l.cone.x, l.cone.y, dot(-L, l.directionView.xyz));
        }
        color += phong ? shadeBlinnPhong(N, V, L, s.albedo, second * 4.0, shininess, radiance)
                       : shadeGGX(N, V, L, s.albedo, roughness, second, radiance);
    }

    uint flags = uint(frame.envParams.w);
    if (!phong && (flags & ENV_IBL) != 0) {
        float3 Nw = worldDir(N);
        float3 R = worldDir(reflect(-V, N));
        float NoV = max(dot(N, V), 1e-4);
        float3 f0 = lerp(0.04, s.albedo, second);
        float3 diffuse = shIrradiance(frame.sh, Nw) * frame.envParams.x * s.albedo * (1.0 - second) / PI;
        float lod = specularLod(roughness, frame.envParams.z);
        float3 dfg;
        if ((flags & ENV_DFG_LUT) != 0) {
            float2 ab = dfgLut.SampleLevel(linearClamp, float2(NoV, roughness), 0.0);
            dfg = f0 * ab.x + ab.y;
        } else {
            dfg = envBRDFApprox(f0, roughness, NoV);
        }
        float2 vis = ambientVisibility.SampleLevel(pointClamp, uv, 0.0);
        float3 weight = dfg * specularOcclusion(NoV, vis.g, roughness * roughness) * s.ao;
        specularWeight = float4(weight, 1.0);
        color += diffuse * vis.r * s.ao + sky(R, lod) * weight;
    } else {
        color += frame.ambient.rgb * s.albedo * s.ao * ambientVisibility.SampleLevel(pointClamp, uv, 0.0).r;  // the thesis's constant ambient
        if (!phong) {  // no image-based light to replace: the weight a reflection gets
            float NoV = max(dot(N, V), 1e-4);
            specularWeight = float4(envBRDFApprox(lerp(0.04, s.albedo, second), roughness, NoV) * s.ao, 0.0);
        }
    }
    return color + s.emissive.rgb;
}

// The pixel's motion: the nearest sample's surface, or the sky's when no sample has one (worked
// out only there: most pixels have a surface).
float2 velocity(int2 p, float2 uv) {
#if MSAA_SAMPLES > 1
    int nearest = 0;
    float d = gDepth.Load(p, 0);
    for (int k = 1; k < MSAA_SAMPLES; ++k) {
        float dk = gDepth.Load(p, k);
        if (dk > d) d = dk, nearest = k;  // reversed Z: larger is nearer
    }
    if (d > 0.0) return gVelocity.Load(p, nearest);
#else
    if (gDepth.Load(int3(p, 0)) > 0.0) return gVelocity.Load(int3(p, 0));
#endif
    return skyVelocity(frame.invProj, frame.invView, frame.viewProjUnjittered, frame.prevViewProjUnjittered, uv);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    uint2 size = uint2(frame.viewport.xy);
    if (any(id.xy >= size)) return;
    int2 p = int2(id.xy);
    float2 uv = (float2(id.xy) + 0.5) * frame.viewport.zw;
    Surface s0 = fetch(p, 0);
    outVelocity[id.xy] = float4(velocity(p, uv), 0.0, 0.0);
#if MSAA_SAMPLES > 1
    // Classify with depth and normal only (the cheap fetches); fetch everything per sample only
    // on edges.
    bool edge = false;
    for (int k = 1; k < MSAA_SAMPLES && !edge; ++k) {
        float dk = gDepth.Load(p, k);
        float3 nk = decodeNormal(gNormal.Load(p, k));
        // Reversed-Z depth is about near/distance, so a relative difference in depth is one in
        // distance: 2% tells a silhouette from a slanted surface within one pixel.
        edge = abs(dk - s0.depth) > 0.02 * max(s0.depth, dk) || dot(nk, s0.n) < 0.99;
    }
    float3 c;
    float4 spec;
    if (edge) {
        float3 sum = 0.0;
        float4 specSum = 0.0;
        float wsum = 0.0;
        for (int k = 0; k < MSAA_SAMPLES; ++k) {
            float4 sk;
            float3 ck = shade(k == 0 ? s0 : fetch(p, k), uv, sk);
            float w = resolveWeight(ck);
            sum += ck * w;
            specSum += sk * w;
            wsum += w;
        }
        c = sum / wsum;
        spec = specSum / wsum;
    } else {
        c = shade(s0, uv, spec);
    }
    outColor[id.xy] = float4(c, 1.0);
    outSpecular[id.xy] = spec;
    outDepth[id.xy] = float4(s0.depth, 0, 0, 0);
    outNormal[id.xy] = float4(encodeNormal(s0.n), 0, 0);
    outMaterial[id.xy] = s0.material;
#else
    float4 spec;
    bool coverage = (uint(frame.envParams.w) & ENV_COVERAGE) != 0;
    outColor[id.xy] = float4(shade(s0, uv, spec), coverage && s0.depth <= 0.0 ? 0.0 : 1.0);
    outSpecular[id.xy] = spec;
#endif
}
