// Auto exposure: a luminance histogram in compute (256 bins of log2 luminance between minEv and
// maxEv), then one group reads it, drops the darkest and brightest fractions, meters the average
// of the rest and moves the exposure toward key / average at the adaptation speed (in EV/s,
// exponential, one fixed 1/60 s step per frame so runs are reproducible).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> hdr;
BIND(1) RWStructuredBuffer<uint> histogram;   // 256 bins
BIND(2) RWStructuredBuffer<float> state;      // [0] exposure, [1] metered luminance, [2] initialised

#include "post/exposure_push.hlsli"
[[vk::push_constant]] ConstantBuffer<ExposurePush> pc;

groupshared uint localBins[256];

[numthreads(16, 16, 1)]
void buildHistogram(uint3 id : SV_DispatchThreadID, uint gi : SV_GroupIndex) {
    localBins[gi] = 0;
    GroupMemoryBarrierWithGroupSync();
    if (all(id.xy < pc.size)) {
        float l = luminance(max(hdr.Load(int3(id.xy, 0)).rgb, 0.0));
        float ev = log2(max(l, 1e-8));
        uint bin = uint(clamp((ev - pc.minEv) / (pc.maxEv - pc.minEv), 0.0, 1.0) * 255.0);
        InterlockedAdd(localBins[bin], 1u);
    }
    GroupMemoryBarrierWithGroupSync();
    if (localBins[gi] != 0) InterlockedAdd(histogram[gi], localBins[gi]);
}

groupshared float sums[256];
groupshared float counts[256];

[numthreads(256, 1, 1)]
void adapt(uint gi : SV_GroupIndex) {
    // Prefix sums are cheap for 256 bins: let thread 0 do the metering walk.
    if (gi == 0) {
        float total = 0.0;
        for (uint i = 0; i < 256; ++i) total += float(histogram[i]);
        float lo = total * pc.lowFraction, hi = total * (1.0 - pc.highFraction);
        float acc = 0.0, sumEv = 0.0, n = 0.0;
        for (uint b = 0; b < 256; ++b) {
            float c = float(histogram[b]);
            float from = max(acc, lo), to = min(acc + c, hi);
            if (to > from) {
                float ev = pc.minEv + (float(b) + 0.5) / 256.0 * (pc.maxEv - pc.minEv);
                sumEv += ev * (to - from);
                n += to - from;
            }
            acc += c;
        }
        float avgEv = n > 0.0 ? sumEv / n : 0.0;
        float target = log2(pc.key) - avgEv;  // exposure (EV) that maps the average to the key
        float current = state[2] > 0.5 ? state[0] : 0.0;  // a fresh camera starts at 0 EV
        float next = current + (target - current) * (1.0 - exp(-pc.dt * pc.speed));
        state[0] = next;
        state[1] = exp2(avgEv);
        state[2] = 1.0;
    }
}
