// The bandwidth floor: the cheapest full-screen pass there is, one read and one write per pixel.
#define BIND(n) [[vk::binding(n, 0)]]
BIND(0) Texture2D<float4> src;
BIND(1) RWTexture2D<float4> dst;
#include "bench/copy_push.hlsli"
[[vk::push_constant]] ConstantBuffer<CopyPush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    dst[id.xy] = src.Load(int3(id.xy, 0));
}
