// Motion blur, variant `simple` (post/motion_blur.h): each pixel averages `samples` reads along
// its own motion (the per-pixel gather of GPU Gems 3, ch. 27, Rosado 2007), centred on the pixel
// as the reconstruction's blur is, stratified and jittered per pixel. It knows nothing of depth or
// of its neighbours' motion: a moving object's blur stays inside its silhouette, and a still
// object's colour is smeared by the moving background around it.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> colour;       // linear HDR
BIND(1) Texture2D<float2> velocityTex;  // UV per frame
BIND(2) SamplerState linearClamp;       // unused: addFullscreenPass binds it
BIND(3) RWTexture2D<float4> output;

#include "post/motion_blur_push.hlsli"
[[vk::push_constant]] ConstantBuffer<MotionBlurPush> pc;
#include "post/motion_blur_common.hlsli"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    int2 x = int2(id.xy);
    float4 cx = colour.Load(int3(x, 0));
    float2 v = halfMotion(velocityTex.Load(int3(x, 0)));
    if (length(v) <= 0.5 + 1e-3) {  // moves by less than a pixel: unchanged
        output[x] = cx;
        return;
    }
    // Read i at t = -1 + 2(i + jitter)/samples of the motion ±v: an even cover of the streak.
    float u = jitter(id.xy, pc.frame);
    float3 sum = 0.0;
    for (uint i = 0; i < pc.samples; ++i) {
        float t = -1.0 + 2.0 * (float(i) + u) / float(pc.samples);
        sum += colour.Load(int3(clamp(int2(floor(float2(x) + 0.5 + v * t)), 0, int2(pc.size) - 1), 0)).rgb;
    }
    output[x] = float4(sum / float(pc.samples), cx.a);
}
