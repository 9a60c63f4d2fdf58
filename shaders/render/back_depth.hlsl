// Back-face depth: the closest back face of each pixel (front faces culled, reversed Z), depth
// only. With the G-buffer's front depth it bounds each pixel's object in depth, so that SSR's
// tracer knows a ray behind a surface is inside the object (a hit) or past it (the ray goes on),
// instead of guessing with one thickness for every object.
#include "common/frame.hlsli"

BIND(1) StructuredBuffer<InstanceData> instances;

#include "render/gbuffer_push.hlsli"
[[vk::push_constant]] ConstantBuffer<GBufferPush> pc;

float4 vsMain([[vk::location(0)]] float3 position : POSITION) : SV_Position {
    return mul(instances[pc.instance].modelViewProj, float4(position, 1.0));
}
