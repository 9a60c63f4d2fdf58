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
#include "render/surface.hlsli"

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
    float clipDistance : SV_ClipDistance0;  // frame.clipPlane's side
};

VSOut vsMain(VSIn i) {
    InstanceData inst = instances[pc.instance];
    VSOut o;
    o.clip = mul(inst.modelViewProj, float4(i.position, 1.0));
    o.clipDistance = dot(frame.clipPlane, float4(mul(inst.modelView, float4(i.position, 1.0)).xyz, 1.0));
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
    if ((uint(m.params2.z) & MAT_ALPHA_MASK) != 0 && m.baseColor.a * baseColorTex.Sample(baseColorSampler, i.uv).a < m.params2.y) discard;
    SurfaceInput si;
    si.normal = i.normal;
    si.tangent = i.tangent;
    si.uv = i.uv;
    si.uvDx = ddx(i.uv);
    si.uvDy = ddy(i.uv);
    si.clipNow = i.clipNow;
    si.clipPrev = i.clipPrev;
    si.front = front;
    GBufferTexel t = evaluateSurface(m, si);
    PSOut o;
    o.albedo = t.albedo;
    o.normal = t.normal;
    o.material = t.material;
    o.emissive = t.emissive;
    o.velocity = t.velocity;
    return o;
}
