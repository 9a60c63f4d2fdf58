// Push constants of taa.hlsl and taa_sharpen.hlsl, shared with C++ (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_TAA_PUSH_HLSLI
#define AFTERGLOW_POST_TAA_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
static const uint TAA_HISTORY = 1;          // the history holds the previous frame
static const uint TAA_DEPTH_REJECTION = 2;  // drop history where the surface was hidden
static const uint TAA_UPSCALE = 4;          // render size < output size: weigh samples by distance
struct TaaPush {
    float4x4 viewToPrevView;  // this frame's view space -> the previous frame's
    float4 proj;              // P00, P11, P22, P32 of the (reversed-Z) projection
    uint2 renderSize;         // the input images
    uint2 outputSize;         // the history and the output
    float2 jitter;            // this frame's projection offset, render pixels
    float minBlend;
    float depthTolerance;
    float gamma;
    uint flags;
};
struct TaaSharpenPush { uint2 size; float sharpness; };
SHADER_INTERFACE_END

#endif
