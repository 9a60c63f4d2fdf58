// Bloom, two variants (entry points share one binding layout: two inputs, a sampler, an output).
//  gaussian (the thesis): brightPass keeps pixels whose luminance exceeds the threshold, blur runs a
//    separable 9-tap Gaussian (the thesis's weights) horizontally then vertically, repeated;
//    composite adds the result on top of the image.
//  pyramid (Jimenez 2014, "Next Generation Post Processing in Call of Duty: Advanced Warfare"):
//    downsample with the 13-tap filter (Karis average on the first level against fireflies, with a
//    soft-knee threshold), upsample with a 3x3 tent and accumulate; composite blends in HDR.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> inputA;
BIND(1) Texture2D<float4> inputB;
BIND(2) Texture2D<float4> lensDirt;  // its luminance modulates the composite's bloom
BIND(3) SamplerState linearClamp;
BIND(4) RWTexture2D<float4> output;

#include "post/bloom_push.hlsli"
[[vk::push_constant]] ConstantBuffer<BloomPush> pc;

float2 uvOf(uint2 id) { return (float2(id) + 0.5) / float2(pc.outSize); }

// Soft-knee threshold on the brightest channel (quadratic knee, as in many engines after Karis).
float3 prefilter(float3 c) {
    float br = max(c.r, max(c.g, c.b));
    float rq = clamp(br - pc.threshold + pc.knee, 0.0, 2.0 * pc.knee);
    rq = pc.knee > 0.0 ? rq * rq / (4.0 * pc.knee + 1e-5) : 0.0;
    float w = max(rq, br - pc.threshold) / max(br, 1e-5);
    return c * w;
}

[numthreads(8, 8, 1)]
void brightPass(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    float3 c = inputA.Load(int3(id.xy, 0)).rgb;
    output[id.xy] = float4(luminance(c) > pc.threshold ? c : 0.0, 1.0);
}

static const float kWeights[5] = {0.2270270270, 0.1945945946, 0.1216216216, 0.0540540541, 0.0162162162};

[numthreads(8, 8, 1)]
void blur(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy);
    float3 sum = inputA.SampleLevel(linearClamp, uv, 0).rgb * kWeights[0];
    for (int i = 1; i < 5; ++i) {
        float2 o = pc.direction * pc.texelA * float(i);
        sum += (inputA.SampleLevel(linearClamp, uv + o, 0).rgb + inputA.SampleLevel(linearClamp, uv - o, 0).rgb) * kWeights[i];
    }
    output[id.xy] = float4(sum, 1.0);
}

float karisWeight(float3 c) { return 1.0 / (1.0 + luminance(c)); }

[numthreads(8, 8, 1)]
void downsample(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy), t = pc.texelA;
    #define S(x, y) inputA.SampleLevel(linearClamp, uv + t * float2(x, y), 0).rgb
    float3 a = S(-2, -2), b = S(0, -2), c = S(2, -2);
    float3 d = S(-1, -1), e = S(1, -1);
    float3 f = S(-2, 0), g = S(0, 0), h = S(2, 0);
    float3 i = S(-1, 1), j = S(1, 1);
    float3 k = S(-2, 2), l = S(0, 2), m = S(2, 2);
    #undef S
    float3 result;
    if (pc.firstLevel != 0) {
        // Five overlapping boxes, each weighted by 1/(1+luma) (Karis average) to tame fireflies.
        float3 g0 = (d + e + i + j) * 0.25, g1 = (a + b + f + g) * 0.25, g2 = (b + c + g + h) * 0.25;
        float3 g3 = (f + g + k + l) * 0.25, g4 = (g + h + l + m) * 0.25;
        float w0 = karisWeight(g0) * 0.5, w1 = karisWeight(g1) * 0.125, w2 = karisWeight(g2) * 0.125;
        float w3 = karisWeight(g3) * 0.125, w4 = karisWeight(g4) * 0.125;
        result = (g0 * w0 + g1 * w1 + g2 * w2 + g3 * w3 + g4 * w4) / (w0 + w1 + w2 + w3 + w4);
        result = prefilter(result);
    } else {
        // Weights: 0.5 for the inner box, 0.125 for each of the four outer ones (per tap below).
        result = (d + e + i + j) * 0.125 + g * 0.125 + (b + f + h + l) * 0.0625 + (a + c + k + m) * 0.03125;
    }
    output[id.xy] = float4(result, 1.0);
}

[numthreads(8, 8, 1)]
void upsample(uint3 id : SV_DispatchThreadID) {
    // inputA: the coarser accumulated level; inputB: this level's downsample.
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy), t = pc.texelA * pc.scale;
    #define S(x, y) inputA.SampleLevel(linearClamp, uv + t * float2(x, y), 0).rgb
    float3 tent = (S(-1, -1) + S(1, -1) + S(-1, 1) + S(1, 1)) + 2.0 * (S(0, -1) + S(-1, 0) + S(1, 0) + S(0, 1)) + 4.0 * S(0, 0);
    #undef S
    output[id.xy] = float4(tent / 16.0 + inputB.SampleLevel(linearClamp, uv, 0).rgb, 1.0);
}

[numthreads(8, 8, 1)]
void composite(uint3 id : SV_DispatchThreadID) {
    // inputA: the image; inputB: the bloom (any resolution, filtered).
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy);
    float3 c = inputA.Load(int3(id.xy, 0)).rgb;
    float3 b = inputB.SampleLevel(linearClamp, uv, 0).rgb;
    b *= 1.0 + pc.dirt * luminance(lensDirt.SampleLevel(linearClamp, uv, 0).rgb);
    float3 r = pc.mode == 0 ? c + b * pc.intensity : lerp(c, b * pc.scale, pc.intensity);
    output[id.xy] = float4(r, 1.0);
}
