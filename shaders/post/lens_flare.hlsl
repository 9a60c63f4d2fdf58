// Lens flare, two variants (entry points share one layout: two inputs, a sampler, an output).
//  sprites (the thesis's): procedural ghost sprites (soft discs, rings, hexagons) placed along the
//    screen-space vector from the projected light through the centre at a fixed step, a tint per
//    ghost, size relative to the viewport height, stronger as the light nears the centre, and
//    scaled by the light's visibility measured from the depth buffer around it (occluded or off
//    screen: no flare).
//  screen (Chapman 2017, "Pseudo Lens Flare"): threshold a downsampled image, sample it at ghost
//    positions mirrored through the centre with chromatic aberration, add a halo ring, blur the
//    result (Chapman blurs it too: unblurred ghosts are hard-edged copies of every bright shape,
//    split into red, green and blue by the aberration), then modulate by a procedural starburst
//    and add to the image. Unlike Chapman's sketch, ghost and halo samples do not wrap around
//    the screen edges (frac() there made blocks from the opposite side of the frame).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> inputA;
BIND(1) Texture2D<float4> inputB;
BIND(2) Texture2D<float4> lensDirt;  // screen composite: its luminance modulates the flare
BIND(3) SamplerState linearClamp;
BIND(4) RWTexture2D<float4> output;

#include "post/lens_flare_push.hlsli"
[[vk::push_constant]] ConstantBuffer<LensFlarePush> pc;

float2 uvOf(uint2 id) { return (float2(id) + 0.5) / float2(pc.outSize); }
float viewZ(float d) { return -pc.projZ.y / (d + pc.projZ.x); }

// Fraction of a small disc around the light that is not covered by nearer geometry; `depth`
// is the frame's depth buffer.
float lightVisibility(Texture2D<float4> depth) {
    if (pc.inFront < 0.5 || any(pc.lightUv < 0.0) || any(pc.lightUv > 1.0)) return 0.0;
    uint dw, dh;
    depth.GetDimensions(dw, dh);
    int2 size = int2(dw, dh);
    float visible = 0.0;
    int2 centre = int2(pc.lightUv * float2(size));
    for (int y = -2; y <= 2; ++y)
        for (int x = -2; x <= 2; ++x) {
            // Depth is fetched, not filtered (depth formats need not support linear filtering).
            int2 p = clamp(centre + int2(x, y) * 3, int2(0, 0), size - 1);
            float d = depth.Load(int3(p, 0)).r;
            // Reversed Z: larger is nearer. Sky (0) never hides; a light at infinity (0) is hidden by
            // any geometry; otherwise compare view distances with the bias.
            bool hidden = pc.lightDepth <= 0.0 ? d > 0.0 : (d > pc.lightDepth && viewZ(d) > viewZ(pc.lightDepth) + pc.occlusionBias);
            visible += hidden ? 0.0 : 1.0;
        }
    return visible / 25.0;
}

static const float3 kTints[8] = {float3(1.0, 0.6, 0.3), float3(0.4, 0.8, 1.0), float3(0.8, 1.0, 0.5), float3(1.0, 0.4, 0.8),
                                 float3(0.5, 0.5, 1.0), float3(1.0, 0.9, 0.5), float3(0.5, 1.0, 0.9), float3(1.0, 0.5, 0.4)};

float ghostShape(float2 d, float r, uint kind) {
    float l = length(d) / r;
    if (kind == 0) return saturate(1.0 - l * l);                        // soft disc
    if (kind == 1) return saturate(1.0 - abs(l - 0.85) * 8.0) * 0.8;    // ring
    // hexagon (aperture blades): distance to the nearest edge of a regular hexagon
    float2 a = abs(d) / r;
    float hex = max(a.x * 0.866025 + a.y * 0.5, a.y);
    return saturate((1.0 - hex) * 6.0) * 0.6;
}

// Once per frame: the light's visibility into a 1×1 image (inputB: depth).
[numthreads(1, 1, 1)]
void visibility(uint3 id : SV_DispatchThreadID) {
    output[uint2(0, 0)] = float4(lightVisibility(inputB), 0, 0, 1);
}

[numthreads(8, 8, 1)]
void sprites(uint3 id : SV_DispatchThreadID) {
    // inputA: image, inputB: the 1×1 visibility.
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy);
    float3 c = inputA.Load(int3(id.xy, 0)).rgb;
    float vis = inputB.Load(int3(0, 0, 0)).r;
    float3 flare = 0.0;
    if (vis > 0.0) {
        float2 toCentre = float2(0.5, 0.5) - pc.lightUv;
        float centreFade = saturate(1.0 - length(toCentre) * 1.2);  // stronger near the centre
        for (uint i = 0; i < pc.ghosts; ++i) {
            float2 pos = pc.lightUv + toCentre * (pc.step * float(i + 1));
            float r = pc.size * (0.5 + 0.35 * float((i * 7) % 5));  // sizes relative to the viewport height
            float2 d = (uv - pos) * float2(pc.aspect, 1.0);
            flare += kTints[i % 8] * ghostShape(d, r, i % 3);
        }
        flare *= pc.lightColor.rgb * pc.intensity * vis * (0.25 + 0.75 * centreFade);
    }
    output[id.xy] = float4(c + flare, 1.0);
}

[numthreads(8, 8, 1)]
void bright(uint3 id : SV_DispatchThreadID) {
    // Downsample (box over the 4x area this texel covers, bilinear taps) and threshold.
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy), t = 1.0 / float2(pc.outSize);
    float3 c = 0.0;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) c += inputA.SampleLevel(linearClamp, uv + (float2(x, y) - 0.5) * t * 0.5, 0).rgb;
    c *= 0.25;
    // Threshold on luminance, keeping the colour's hue (a per-channel threshold shifts hues toward
    // the brightest channel, which the aberration then splits into saturated fringes).
    float l = dot(c, float3(0.2126, 0.7152, 0.0722));
    output[id.xy] = float4(c * (max(l - pc.threshold, 0.0) / max(l, 1e-4)), 1.0);
}

float3 sampleAberrated(float2 uv, float2 dir) {
    float2 o = dir * pc.distortion / float2(pc.outSize);
    return float3(inputA.SampleLevel(linearClamp, uv + o, 0).r, inputA.SampleLevel(linearClamp, uv, 0).g,
                  inputA.SampleLevel(linearClamp, uv - o, 0).b);
}

// 1 inside the screen, fading to 0 over the outer 5% (no sample from beyond an edge).
float insideScreen(float2 uv) {
    float2 edge = min(uv, 1.0 - uv);
    return saturate(min(edge.x, edge.y) / 0.05);
}

[numthreads(8, 8, 1)]
void features(uint3 id : SV_DispatchThreadID) {
    // inputA: thresholded image. Ghosts along the line through the centre, and a halo.
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = 1.0 - uvOf(id.xy);  // mirrored through the centre
    float2 ghostVec = (0.5 - uv) * pc.step;
    float2 dir = normalize(ghostVec + 1e-6);
    float3 result = 0.0;
    for (uint i = 0; i < pc.ghosts; ++i) {
        float2 o = uv + ghostVec * float(i);
        float w = pow(1.0 - saturate(length(0.5 - o) / 0.70710678), 10.0);  // ghosts from the centre only
        result += sampleAberrated(o, dir) * w * insideScreen(o);
    }
    float2 ho = uv + dir * pc.size;
    float hw = pow(1.0 - saturate(length(0.5 - ho) / 0.70710678), 5.0);
    result += sampleAberrated(ho, dir) * hw * insideScreen(ho);
    output[id.xy] = float4(result, 1.0);
}

// Separable Gaussian (sigma 3 texels, 13 taps) along (blurX, blurY), on the features.
[numthreads(8, 8, 1)]
void blur(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy), texel = float2(pc.blurX, pc.blurY) / float2(pc.outSize);
    float3 sum = 0.0;
    float total = 0.0;
    for (int i = -6; i <= 6; ++i) {
        float w = exp(-float(i * i) / (2.0 * 9.0));
        sum += inputA.SampleLevel(linearClamp, uv + texel * float(i), 0).rgb * w;
        total += w;
    }
    output[id.xy] = float4(sum / total, 1.0);
}

[numthreads(8, 8, 1)]
void composite(uint3 id : SV_DispatchThreadID) {
    // inputA: image, inputB: flare features (lower resolution, filtered).
    if (any(id.xy >= pc.outSize)) return;
    float2 uv = uvOf(id.xy);
    float3 c = inputA.Load(int3(id.xy, 0)).rgb;
    float3 f = inputB.SampleLevel(linearClamp, uv, 0).rgb;
    // Procedural starburst: streaks by angle about the centre.
    float2 d = (uv - 0.5) * float2(pc.aspect, 1.0);
    float ang = atan2(d.y, d.x);
    float burst = 0.6 + 0.4 * pow(abs(sin(ang * 6.0)), 8.0) + 0.2 * pow(abs(sin(ang * 17.0 + 1.3)), 16.0);
    float dirt = 1.0 + pc.dirt * luminance(lensDirt.SampleLevel(linearClamp, uv, 0).rgb);
    output[id.xy] = float4(c + f * burst * dirt * pc.intensity, 1.0);
}
