// A material evaluated on interpolated vertex attributes, as the G-buffer stores it: the raster
// G-buffer pass (texture derivatives from the pixel quad) and the visibility resolve (analytic
// derivatives from the triangle) share it, so both paths write the same surface.
#ifndef AFTERGLOW_RENDER_SURFACE_HLSLI
#define AFTERGLOW_RENDER_SURFACE_HLSLI
#include "common/frame.hlsli"

BIND(0) ConstantBuffer<FrameConstants> frame;
BIND(1) StructuredBuffer<InstanceData> instances;
BIND(2) StructuredBuffer<MaterialData> materials;
BIND(3) Texture2D<float4> baseColorTex;
BIND(4) Texture2D<float4> normalTex;
BIND(5) Texture2D<float4> metalRoughTex;   // glTF: g roughness, b metallic
BIND(6) Texture2D<float4> occlusionTex;    // r
BIND(7) Texture2D<float4> emissiveTex;
BIND(8) Texture2D<float4> specularTex;     // Blinn-Phong specular map (r)
// Each texture's own sampler: glTF gives every texture its wrap and filter modes.
BIND(9) SamplerState baseColorSampler;
BIND(10) SamplerState normalSampler;
BIND(11) SamplerState metalRoughSampler;
BIND(12) SamplerState occlusionSampler;
BIND(13) SamplerState emissiveSampler;
BIND(14) SamplerState specularSampler;

struct SurfaceInput {
    float3 normal;              // view space, interpolated
    float4 tangent;             // view space xyz, w the bitangent's sign
    float2 uv, uvDx, uvDy;      // and its change over one pixel in x and in y (the mip selection)
    float4 clipNow, clipPrev;   // unjittered clip positions now and in the previous frame
    bool front;
};

struct GBufferTexel {
    float4 albedo;
    float2 normal;
    float4 material;
    float4 emissive;
    float2 velocity;
};

#define SAMPLE_SURFACE(tex, smp, i) tex.SampleGrad(smp, i.uv, i.uvDx, i.uvDy)

GBufferTexel evaluateSurface(MaterialData m, SurfaceInput i) {
    uint flags = uint(m.params2.z);
    float4 base = m.baseColor * SAMPLE_SURFACE(baseColorTex, baseColorSampler, i);
    float3 n = normalize(i.normal);
    float3 t = i.tangent.xyz - n * dot(n, i.tangent.xyz);
    float tl = length(t);
    if (tl > 1e-6 && (flags & MAT_NORMAL_MAP) != 0) {
        float3 ts = SAMPLE_SURFACE(normalTex, normalSampler, i).xyz * 2.0 - 1.0;
        t /= tl;
        float3 b = cross(n, t) * i.tangent.w;
        n = normalize(ts.x * t + ts.y * b + ts.z * n);
    }
    if (!i.front) n = -n;  // double-sided: the back face's normal faces the viewer

    float4 mr = SAMPLE_SURFACE(metalRoughTex, metalRoughSampler, i);
    float ao = SAMPLE_SURFACE(occlusionTex, occlusionSampler, i).r;
    bool phong = (flags & MAT_BLINN_PHONG) != 0;
    float roughness = phong ? sqrt(2.0 / (m.params.w + 2.0)) : m.params.x * mr.g;
    float second = phong ? m.params.z * SAMPLE_SURFACE(specularTex, specularSampler, i).r / 4.0 : m.params.y * mr.b;

    GBufferTexel o;
    o.albedo = float4(base.rgb, ao);
    o.normal = encodeNormal(n);
    o.material = float4(saturate(roughness), saturate(second), m.params2.x, phong ? 1.0 : 0.0);
    o.emissive = float4(m.emissive.rgb * SAMPLE_SURFACE(emissiveTex, emissiveSampler, i).rgb, 1.0);
    o.velocity = clipToUv(i.clipNow) - clipToUv(i.clipPrev);
    return o;
}

#endif
