// The effect tests/post/registry_test.cpp defines and registers: display values mixed toward
// their inverse by `amount`. It exists only in the tests.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> ldr;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> output;

struct Push { uint2 size; float amount; };
[[vk::push_constant]] ConstantBuffer<Push> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float4 c = ldr.Load(int3(id.xy, 0));
    output[id.xy] = float4(lerp(c.rgb, 1.0 - c.rgb, pc.amount), 1.0);
}
