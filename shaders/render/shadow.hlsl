// Shadow map: depth only, from the directional light (orthographic, reversed Z).
#include "render/shadow_push.hlsli"
[[vk::push_constant]] ConstantBuffer<ShadowPush> pc;

float4 vsMain([[vk::location(0)]] float3 position : POSITION) : SV_Position {
    return mul(pc.lightClipFromModel, float4(position, 1.0));
}
