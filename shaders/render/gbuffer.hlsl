// G-buffer pass (raster). The fragment shader only samples the material's textures (hardware
// derivatives choose the mips), applies the normal map and writes the compact G-buffer:
//   target 0  albedo    RGBA8 sRGB   rgb base colour, a ambient occlusion
//   target 1  normal    RG16F        view-space normal, octahedral
//   target 2  material  RGBA8        r roughness (GGX) or sqrt(2 / (Ns + 2)) (Blinn-Phong, so the
//                                    exponent Ns is recoverable), g metallic (GGX) or Ks / 4
//                                    (Blinn-Phong), b reflectivity, a shading model (0 GGX, 1 BP)
//   target 3  emissive  B10G11R11F   rgb emitted radiance
//   target 4  velocity  RG16F        screen-space motion since the previous frame in UV units
//                                    (this frame's position minus the previous one, jitter
//                                    removed; × the image size gives pixels); 0 where nothing
//                                    was drawn (lighting fills the sky's)
//   depth     D32F, reversed Z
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

#include "render/gbuffer_push.hlsli"
[[vk::push_constant]] ConstantBuffer<GBufferPush> pc;

struct VSIn {
    [[vk::location(0)]] float3 position : POSITION;
    [[vk::location(1)]] float3 normal : NORMAL;
    [[vk::location(2)]] float4 tangent : TANGENT;
    [[vk::location(3)]] float2 uv : TEXCOORD0;
};

struct VSOut {
    float4 clip : SV_Position;
    float3 normal : NORMAL;
    float4 tangent : TANGENT;
    float2 uv : TEXCOORD0;
    // Unjittered clip positions now and in the previous frame, interpolated perspective-correctly
    // (clip coordinates are linear on the triangle) and divided per fragment.
    float4 clipNow : TEXCOORD1;
    float4 clipPrev : TEXCOORD2;
};

VSOut vsMain(VSIn i) {
    InstanceData inst = instances[pc.instance];
    VSOut o;
    o.clip = mul(inst.modelViewProj, float4(i.position, 1.0));
    o.normal = mul((float3x3)inst.normalView, i.normal);
    // normalView[3][3] is -1 for a mirroring instance, whose bitangent flips with it.
    o.tangent = float4(mul((float3x3)inst.modelView, i.tangent.xyz), i.tangent.w * inst.normalView[3][3]);
    o.uv = i.uv;
    o.clipNow = mul(inst.modelViewProjUnjittered, float4(i.position, 1.0));
    o.clipPrev = mul(inst.prevModelViewProjUnjittered, float4(i.position, 1.0));
    return o;
}

struct PSOut {
    float4 albedo : SV_Target0;
    float2 normal : SV_Target1;
    float4 material : SV_Target2;
    float4 emissive : SV_Target3;
    float2 velocity : SV_Target4;
};

PSOut psMain(VSOut i, bool front : SV_IsFrontFace) {
    MaterialData m = materials[pc.material];
    uint flags = uint(m.params2.z);
    float4 base = m.baseColor * baseColorTex.Sample(baseColorSampler, i.uv);
    if ((flags & MAT_ALPHA_MASK) != 0 && base.a < m.params2.y) discard;

    float3 n = normalize(i.normal);
    float3 t = i.tangent.xyz - n * dot(n, i.tangent.xyz);
    float tl = length(t);
    if (tl > 1e-6 && (flags & MAT_NORMAL_MAP) != 0) {
        float3 ts = normalTex.Sample(normalSampler, i.uv).xyz * 2.0 - 1.0;
        t /= tl;
        float3 b = cross(n, t) * i.tangent.w;
        n = normalize(ts.x * t + ts.y * b + ts.z * n);
    }
    if (!front) n = -n;  // double-sided: the back face's normal faces the viewer

    float4 mr = metalRoughTex.Sample(metalRoughSampler, i.uv);
    float ao = occlusionTex.Sample(occlusionSampler, i.uv).r;
    bool phong = (flags & MAT_BLINN_PHONG) != 0;
    float roughness = phong ? sqrt(2.0 / (m.params.w + 2.0)) : m.params.x * mr.g;
    float second = phong ? m.params.z * specularTex.Sample(specularSampler, i.uv).r / 4.0 : m.params.y * mr.b;

    PSOut o;
    o.albedo = float4(base.rgb, ao);
    o.normal = encodeNormal(n);
    o.material = float4(saturate(roughness), saturate(second), m.params2.x, phong ? 1.0 : 0.0);
    o.emissive = float4(m.emissive.rgb * emissiveTex.Sample(emissiveSampler, i.uv).rgb, 1.0);
    o.velocity = clipToUv(i.clipNow) - clipToUv(i.clipPrev);
    return o;
}
