// Shows one graph resource full screen (the viewer's debug view), mapped for display by MODE:
//  0 HDR colour (scaled by the exposure, then Reinhard, sRGB)   1 display values as they are
//  2 reversed-Z depth
//  3 octahedral normal (n*0.5+0.5)   4 alpha channel (e.g. SSR confidence)
//  5 velocity (UV units): hue is the direction of motion (red +x, towards yellow-green +y, i.e.
//    down), brightness its length, full at 16 output pixels × 2^-EV; still pixels are black
//  6 R as a grey level, as it is (a visibility such as ao.visibility)
// mainIds: an integer image (the visibility buffer's triangle ids), its first channel hashed to
// a colour per value, 0 black.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> source;
BIND(1) SamplerState pointClamp;
BIND(2) RWTexture2D<float4> output;
BIND(3) Texture2D<uint4> idSource;

#include "render/debug_view_push.hlsli"
[[vk::push_constant]] ConstantBuffer<DebugViewPush> pc;

float3 hueColor(float h) {  // h in [0, 1): fully saturated hue
    float3 k = abs(frac(h + float3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0;
    return saturate(k);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    uint w, h;
    source.GetDimensions(w, h);
    int2 p = int2((float2(id.xy) + 0.5) / float2(pc.size) * float2(w, h));  // nearest: any size, any format
    float4 v = source.Load(int3(p, 0));
    float3 c;
    if (pc.mode == 0) {
        float3 e = max(v.rgb, 0.0) * pc.exposure;
        c = srgbEncode(e / (1.0 + e));
    }
    else if (pc.mode == 1) c = v.rgb;
    else if (pc.mode == 2) c = v.r > 0.0 ? saturate(v.r * pc.depthScale) : float3(0.0, 0.0, 0.1);  // sky tinted
    else if (pc.mode == 3) c = decodeNormal(v.rg) * 0.5 + 0.5;
    else if (pc.mode == 5) {
        float2 px = v.rg * float2(pc.size);
        float len = length(px);
        c = len > 0.0 ? hueColor(frac(atan2(px.y, px.x) / (2.0 * PI) + 1.0)) * saturate(len / 16.0 * pc.exposure) : 0.0;
    }
    else if (pc.mode == 6) c = v.rrr;
    else c = v.aaa;
    output[id.xy] = float4(c, 1.0);
}

[numthreads(8, 8, 1)]
void mainIds(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    uint w, h;
    idSource.GetDimensions(w, h);
    int2 p = int2((float2(id.xy) + 0.5) / float2(pc.size) * float2(w, h));
    uint v = idSource.Load(int3(p, 0)).r;
    // A 32-bit integer hash (Wellons' "lowbias32") spreads neighbouring ids over distinct colours.
    uint x = v;
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    float3 c = v == 0u ? 0.0 : 0.25 + 0.75 * float3(x & 255u, (x >> 8) & 255u, (x >> 16) & 255u) / 255.0;
    output[id.xy] = float4(c, 1.0);
}
