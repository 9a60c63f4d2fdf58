// What every per-pixel step of a fused pass sees (post/pointwise.h): the pixel, and the float4
// parameters the chain uploads for the steps (each step reads its own from index `at`).
#ifndef AFTERGLOW_POST_POINTWISE_COMMON_HLSLI
#define AFTERGLOW_POST_POINTWISE_COMMON_HLSLI
#include "common/frame.hlsli"
#include "post/pointwise_push.hlsli"

[[vk::push_constant]] ConstantBuffer<PointwisePush> pc;
BIND(2) StructuredBuffer<float4> params;

struct Pixel {
    uint2 xy;     // the pixel
    float2 uv;    // its centre in [0, 1]²
    uint2 size;   // the image's size
    uint frame;   // frames rendered before this one (FrameParams::index): animated steps vary by it
};
#endif
