// Push constants of the ambient-occlusion passes (shaders/post/ao_*.hlsl), shared with C++ (see
// common/interop.hlsli).
#ifndef AFTERGLOW_POST_AO_PUSH_HLSLI
#define AFTERGLOW_POST_AO_PUSH_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
static const uint AO_SPECULAR_OCCLUSION = 1;  // G follows R (else 1: no specular occlusion)
static const uint AO_HISTORY = 2;             // the temporal history holds the previous frame
struct AoPush {
    float4 proj;      // P00, P11, P22, P32 of the (reversed-Z) projection
    uint2 fullSize;   // the G-buffer's size (the lit image's)
    uint2 aoSize;     // where occlusion is computed: fullSize, or its half
    float scale;      // G-buffer pixels per AO texel (1 or 2)
    float radius;     // world (view) units
    float falloff;    // gtao: fraction of the radius over which an occluder's weight fades
    float thickness;  // gtao: how far the horizon falls back behind a thin occluder
    float bias;       // ssao: view units
    uint count;       // ssao: samples; gtao: slices
    uint steps;       // gtao: samples per side of a slice
    uint frame;       // noise phase: the frame index when accumulating, else 0
    float intensity;
    float power;
    uint flags;
    float pad;
};
struct AoTemporalPush {
    float4x4 viewToPrevView;  // this frame's view space -> the previous frame's
    float4 proj;
    uint2 fullSize;
    uint2 aoSize;
    float scale;
    float minBlend;  // 1 / temporal_frames
    uint flags;
    float pad;
};
SHADER_INTERFACE_END

#endif
