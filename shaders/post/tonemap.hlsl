// Exposure, tone mapping and display encoding: HDR (linear) in, 8-bit display values out.
// Operators (OPERATOR define, values OPERATOR_* in tonemap_push.hlsli):
//  0 clamp
//  1 exponential        1 - exp(-k c)                       (the thesis's curve, k = 0.6)
//  2 reinhard           c / (1 + c)                          (Reinhard et al. 2002, eq. 3)
//  3 reinhard_extended  c (1 + c / W²) / (1 + c)             (ibid., eq. 4; W = white point)
//  4 aces_fitted        Hill's fit of the ACES RRT+ODT (BakingLab, ACES.hlsl)
//  5 hable              Uncharted 2 filmic curve (Hable 2010), exposure bias 2, W = 11.2
//  6 agx                Wrensch's minimal AgX (2023): inset matrix, log2 range, polynomial
//                       contrast fit, outset matrix. Not Sobotka's original AgX base
//                       transform (a 3D LUT); it approximates that look.
//  7 pbr_neutral        Khronos PBR Neutral (2024)
// Encoding: sRGB (IEC 61966-2-1) or a plain power 1/gamma (the thesis used 1/1.8).
#include "common/frame.hlsli"
#include "post/tonemap_operators.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) RWTexture2D<float4> ldr;
BIND(2) StructuredBuffer<float> exposureState;  // [0] auto exposure in EV (see exposure.hlsl)

#include "post/tonemap_push.hlsli"
[[vk::push_constant]] ConstantBuffer<TonemapPush> pc;

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float scale = pc.exposure * (pc.autoExposure != 0 ? exp2(exposureState[0]) : 1.0);
    float3 c = max(hdr.Load(int3(id.xy, 0)).rgb, 0.0) * scale;
    c = tonemap(c, pc.k, pc.white);
    c = pc.srgb != 0 ? srgbEncode(c) : pow(saturate(c), 1.0 / pc.gamma);
    ldr[id.xy] = float4(c, 1.0);
}
