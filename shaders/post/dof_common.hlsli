// What every depth-of-field pass shares (post/dof.h): the push constants, the circle of
// confusion and the layers' membership.
#ifndef AFTERGLOW_POST_DOF_COMMON_HLSLI
#define AFTERGLOW_POST_DOF_COMMON_HLSLI
#include "post/dof_push.hlsli"
[[vk::push_constant]] ConstantBuffer<DofPush> pc;

// Reversed-Z depth → 1 / view depth (0 for the sky, depth 0: infinitely far).
float inverseViewDepth(float depth) { return depth > 0.0 ? (depth + pc.proj.z) / pc.proj.w : 0.0; }

// Signed radius in full-resolution pixels: > 0 behind the focus plane, < 0 in front.
float cocRadius(float depth, float focusDistance) {
    float r = pc.lens.x * (1.0 / focusDistance - inverseViewDepth(depth));
    return clamp(r, -pc.lens.z, pc.lens.z);
}

// How much a pixel of radius r belongs to the far and the near layer: none below half a pixel
// (in focus: the sharp image), fully from 1.5 pixels.
float farWeight(float r) { return saturate(r - 0.5); }
float nearWeight(float r) { return saturate(-r - 0.5); }

// The premultiplied layer sums a composite reads: far colour normalised (it fills the holes the
// nearer pixels leave), near colour over the rest by its coverage.
float3 normalisedLayer(float4 premultiplied) { return premultiplied.rgb / max(premultiplied.a, 1e-4); }

#endif
