// Visibility pass (raster, render.geometry = visibility): depth and the drawn triangle's id
// (render/visibility_data.hlsli) per pixel, nothing else, so the raster units write 8 bytes a
// pixel instead of the G-buffer's 20. Alpha-masked materials sample their base colour's alpha
// (psMasked) and discard below the cutoff as the G-buffer pass does.
#include "common/frame.hlsli"
#include "render/visibility_data.hlsli"

BIND(0) StructuredBuffer<InstanceData> instances;
BIND(1) StructuredBuffer<MaterialData> materials;
BIND(2) Texture2D<float4> baseColorTex;
BIND(3) SamplerState baseColorSampler;
BIND(4) ByteAddressBuffer vertices;
[[vk::push_constant]] ConstantBuffer<VisibilityPush> pc;

float4 vsMain([[vk::location(0)]] float3 position : POSITION) : SV_Position {
    return mul(instances[pc.instance].modelViewProj, float4(position, 1.0));
}

uint psMain(uint primitive : SV_PrimitiveID) : SV_Target0 { return pc.firstTriangle + primitive + 1u; }

struct MaskedOut {
    float4 clip : SV_Position;
    float2 uv : TEXCOORD0;
};

// The pipeline binds positions only; the uv comes from the vertex buffer itself (Vulkan's
// vertex index includes the draw's vertex offset).
MaskedOut vsMasked([[vk::location(0)]] float3 position : POSITION, uint vertex : SV_VertexID) {
    MaskedOut o;
    o.clip = mul(instances[pc.instance].modelViewProj, float4(position, 1.0));
    o.uv = asfloat(vertices.Load2(vertex * 48 + 40));  // render's Vertex: uv at byte 40 of 48
    return o;
}

uint psMasked(MaskedOut i, uint primitive : SV_PrimitiveID) : SV_Target0 {
    MaterialData m = materials[pc.material];
    if (m.baseColor.a * baseColorTex.Sample(baseColorSampler, i.uv).a < m.params2.y) discard;
    return pc.firstTriangle + primitive + 1u;
}
