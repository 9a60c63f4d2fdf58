// The hardware reference for tests/render/compute_raster_test.cpp: depth (the pipeline's D32)
// and the visibility id, 1 + the instance's first triangle + the triangle's index, taken from
// the provoking (first) vertex of de-indexed meshes (no SV_PrimitiveID: lavapipe's context does
// not enable geometryShader).
#include "common/scene_data.hlsli"

struct Push {
    uint instance, firstTriangle, vertexOffset, pad;
};
[[vk::push_constant]] ConstantBuffer<Push> pc;
[[vk::binding(0)]] StructuredBuffer<InstanceData> instances;

struct VsOut {
    float4 pos : SV_Position;
    nointerpolation uint id : ID;
};

VsOut vsMain([[vk::location(0)]] float3 position : POSITION, uint vertex : SV_VertexID) {
    VsOut o;
    o.pos = mul(instances[pc.instance].modelViewProj, float4(position, 1.0));
    o.id = 1 + pc.firstTriangle + (vertex - pc.vertexOffset) / 3;
    return o;
}

uint psMain(VsOut i) : SV_Target0 { return i.id; }
