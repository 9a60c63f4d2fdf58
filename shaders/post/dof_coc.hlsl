// The circle of confusion of every pixel (post/dof.h): signed radius in full-resolution pixels.
// With autofocus the focus distance is the view depth under pc.focusPoint (each thread reads the
// same texel: cached, and no pass of its own).
#include "common/frame.hlsli"

BIND(0) Texture2D<float4> depthTex;
BIND(1) SamplerState linearClamp;
BIND(2) RWTexture2D<float4> outCoc;

#include "post/dof_common.hlsli"

float focusDistance() {
    if ((pc.flags & DOF_AUTOFOCUS) == 0u) return pc.lens.y;
    uint2 at = min(uint2(pc.focusPoint * float2(pc.size)), pc.size - 1u);
    float inv = inverseViewDepth(depthTex.Load(int3(at, 0)).r);
    return inv > 0.0 ? 1.0 / inv : pc.lens.y;  // the sky under the point: the camera's distance
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    if (any(id.xy >= pc.size)) return;
    outCoc[id.xy] = float4(cocRadius(depthTex.Load(int3(id.xy, 0)).r, focusDistance()), 0.0, 0.0, 0.0);
}
