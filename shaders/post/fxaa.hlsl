// FXAA on the display-encoded image, in the manner of Lottes 2009 ("FXAA", NVIDIA white paper):
// local luma contrast decides whether a pixel is on an edge; the edge is horizontal or vertical
// by comparing second differences; the search walks along the edge in both directions until the
// luma pair average changes, and the pixel is resampled across the edge by how far it sits from
// the nearer end; a sub-pixel term softens single-pixel features.
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> ldr;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> output;

#include "post/fxaa_push.hlsli"
[[vk::push_constant]] ConstantBuffer<FxaaPush> pc;

float lumaAt(float2 uv) { return dot(ldr.SampleLevel(linearClamp, uv, 0).rgb, float3(0.299, 0.587, 0.114)); }

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    float2 texel = 1.0 / float2(pc.size);
    float2 uv = (float2(id.xy) + 0.5) * texel;
    float4 centre = ldr.Load(int3(id.xy, 0));
    float M = dot(centre.rgb, float3(0.299, 0.587, 0.114));
    float N = lumaAt(uv + float2(0, -texel.y)), S = lumaAt(uv + float2(0, texel.y));
    float E = lumaAt(uv + float2(texel.x, 0)), W = lumaAt(uv + float2(-texel.x, 0));
    float lo = min(M, min(min(N, S), min(E, W))), hi = max(M, max(max(N, S), max(E, W)));
    float range = hi - lo;
    if (range < max(pc.edgeThresholdMin, hi * pc.edgeThreshold)) { output[id.xy] = centre; return; }

    float NW = lumaAt(uv + float2(-texel.x, -texel.y)), NE = lumaAt(uv + float2(texel.x, -texel.y));
    float SW = lumaAt(uv + float2(-texel.x, texel.y)), SE = lumaAt(uv + float2(texel.x, texel.y));
    // Second differences down the columns (edgeH: luma changes vertically, so an edge runs
    // horizontally) vs along the rows (edgeV); Lottes's horzSpan = edgeHorz >= edgeVert.
    float edgeH = abs(NW - 2.0 * W + SW) + 2.0 * abs(N - 2.0 * M + S) + abs(NE - 2.0 * E + SE);
    float edgeV = abs(NW - 2.0 * N + NE) + 2.0 * abs(W - 2.0 * M + E) + abs(SW - 2.0 * S + SE);
    bool horizontal = edgeH >= edgeV;

    float l1 = horizontal ? N : W, l2 = horizontal ? S : E;
    float g1 = abs(l1 - M), g2 = abs(l2 - M);
    float stepLen = horizontal ? texel.y : texel.x;
    float pairLuma;
    if (g1 >= g2) { stepLen = -stepLen; pairLuma = 0.5 * (l1 + M); } else { pairLuma = 0.5 * (l2 + M); }
    float gradient = 0.25 * max(g1, g2);

    float2 edgeUv = uv + (horizontal ? float2(0, stepLen * 0.5) : float2(stepLen * 0.5, 0));
    float2 along = horizontal ? float2(texel.x, 0) : float2(0, texel.y);
    float2 uvN = edgeUv - along, uvP = edgeUv + along;
    float endN = lumaAt(uvN) - pairLuma, endP = lumaAt(uvP) - pairLuma;
    bool doneN = abs(endN) >= gradient, doneP = abs(endP) >= gradient;
    static const float kSteps[12] = {1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0, 8.0};
    for (uint i = 0; i < pc.searchSteps && !(doneN && doneP); ++i) {
        float q = kSteps[min(i, 11u)];
        if (!doneN) { uvN -= along * q; endN = lumaAt(uvN) - pairLuma; doneN = abs(endN) >= gradient; }
        if (!doneP) { uvP += along * q; endP = lumaAt(uvP) - pairLuma; doneP = abs(endP) >= gradient; }
    }
    float dN = horizontal ? uv.x - uvN.x : uv.y - uvN.y;
    float dP = horizontal ? uvP.x - uv.x : uvP.y - uv.y;
    bool nearerN = dN < dP;
    float span = dN + dP;
    float endLuma = nearerN ? endN : endP;
    // Only blend if the luma at the nearer end moves the other way from the centre.
    bool valid = ((M - pairLuma) < 0.0) != (endLuma < 0.0);
    float edgeOffset = valid ? 0.5 - min(dN, dP) / span : 0.0;

    float avg = (2.0 * (N + S + E + W) + NW + NE + SW + SE) / 12.0;
    float sub = saturate(abs(avg - M) / range);
    sub = (-2.0 * sub + 3.0) * sub * sub;
    float subOffset = sub * sub * pc.subpixel;

    float offset = max(edgeOffset, subOffset);
    float2 finalUv = uv + (horizontal ? float2(0, offset * stepLen) : float2(offset * stepLen, 0));
    output[id.xy] = float4(ldr.SampleLevel(linearClamp, finalUv, 0).rgb, 1.0);
}
