// Ambient occlusion, `ssao`: the classic screen-space method (Mittring 2007, Crytek) in its
// normal-oriented form. `count` points fill the hemisphere of the radius about the normal (more
// of them near the point); each is occluded when the depth buffer at its projection lies more
// than `bias` in front of it, counted only when that surface is within the radius (range check).
// The kernel turns about the normal by a 4×4 per-pixel pattern that the blur removes. What it
// measures is the fraction of the hemisphere's volume left open, not a cosine-weighted
// visibility: the study shows how far that is from the ray-traced value.
#include "post/ao_common.hlsli"

BIND(0) Texture2D<float> aoDepth;
BIND(1) Texture2D<float2> aoNormal;
BIND(2) SamplerState linearClamp;
BIND(3) RWTexture2D<float4> outAo;
[[vk::push_constant]] ConstantBuffer<AoPush> pc;

// Kernel point i of n in the unit hemisphere about +z: directions from a Hammersley set lifted
// cosine-weighted, lengths growing as (i/n)^2 from 0.1 so that most points lie near the centre.
float3 kernelPoint(uint i, uint n, float rotation) {
    float u = (float(i) + 0.5) / float(n);
    float phi = 2.0 * PI * frac(float(reversebits(i)) * 2.3283064e-10 + rotation);
    float r = sqrt(u);
    float3 d = float3(r * cos(phi), r * sin(phi), sqrt(1.0 - u));
    float len = lerp(0.1, 1.0, u * u);
    return d * len;
}

// A tangent frame about N, turned by the pixel's pattern (Gram-Schmidt from a fixed axis).
float3x3 tangentFrame(float3 N) {
    float3 up = abs(N.z) < 0.999 ? float3(0, 0, 1) : float3(1, 0, 0);
    float3 T = normalize(cross(up, N));
    return float3x3(T, cross(N, T), N);  // rows: T, B, N
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.aoSize)) return;
    int2 q = int2(id.xy);
    float z = depthAt(aoDepth, pc.proj, q);
    if (z <= 0.0) {
        outAo[id.xy] = float4(1.0, 0.0, 0.0, 0.0);
        return;
    }
    float3 P = viewAt(pc.proj, aoUv(q, pc.scale, pc.fullSize), z), N = decodeNormal(aoNormal.Load(int3(q, 0)));
    float3x3 tbn = tangentFrame(N);
    float rotation = aoNoise(q, pc.frame).x;
    float occluded = 0.0;
    for (uint i = 0; i < pc.count; ++i) {
        float3 S = P + mul(kernelPoint(i, pc.count, rotation), tbn) * pc.radius;
        float sz = -S.z;
        if (sz <= 0.0) continue;
        float2 uv = float2(pc.proj.x * S.x, pc.proj.y * S.y) / sz * 0.5 + 0.5;
        float2 t = (uv * float2(pc.fullSize) - 0.5) / pc.scale;  // continuous AO texel coordinates
        if (any(t < 0.0) || any(t > float2(pc.aoSize) - 1.0)) continue;
        float sceneZ = depthBetween(aoDepth, linearClamp, pc.proj, t, pc.aoSize);
        if (sceneZ <= 0.0 || sceneZ >= sz - pc.bias) continue;
        occluded += smoothstep(0.0, 1.0, pc.radius / abs(z - sceneZ));  // a far foreground does not count
    }
    outAo[id.xy] = float4(1.0 - occluded / float(pc.count), 0.0, 0.0, 0.0);
}
