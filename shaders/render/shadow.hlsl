// Shadow map: depth only, from the directional light (orthographic, reversed Z).
struct Push { float4x4 lightClipFromModel; };
[[vk::push_constant]] ConstantBuffer<Push> pc;

float4 vsMain([[vk::location(0)]] float3 position : POSITION) : SV_Position {
    return mul(pc.lightClipFromModel, float4(position, 1.0));
}
