// Push constants of smaa_edges.hlsl, smaa_weights.hlsl and smaa_blend.hlsl, shared with C++
// (see common/interop.hlsli).
#ifndef AFTERGLOW_POST_SMAA_PUSH_HLSLI
#define AFTERGLOW_POST_SMAA_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
static const uint SMAA_DIAGONALS = 1;  // search diagonal patterns before the orthogonal ones
struct SmaaEdgesPush {
    uint2 size;
    float threshold;      // least luma (or colour channel) difference that is an edge
    float localContrast;  // an edge is dropped where a neighbouring one is this many times stronger
};
struct SmaaWeightsPush {
    uint2 size;
    uint maxSearchSteps;      // orthogonal: steps of 2 pixels each way
    uint maxSearchStepsDiag;  // diagonal: steps of 1 pixel each way (at most 20, the area texture's reach)
    float cornerRounding;     // 0..1: how much of the blending sharp corners keep
    uint flags;
};
struct SmaaBlendPush { uint2 size; };
SHADER_INTERFACE_END

#endif
