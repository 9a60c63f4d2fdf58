// The temporal effect tests/post/registry_test.cpp defines: this frame mixed with the effect's
// own output of the previous frame (its history), `mix` of it (0 when there is none).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> ldr;
BIND(1) Texture2D<float4> previous;
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> output;

struct Push { uint2 size; float mix; };
[[vk::push_constant]] ConstantBuffer<Push> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float3 c = ldr.Load(int3(id.xy, 0)).rgb, p = previous.Load(int3(id.xy, 0)).rgb;
    output[id.xy] = float4(lerp(c, p, pc.mix), 1.0);
}
