// The G-buffer as the AO passes read it: single-sample, or sample 0 of a multisampled one
// (GBUFFER_SAMPLES > 1), at bindings 0 (depth) and 1 (normal).
#ifndef AFTERGLOW_POST_AO_GBUFFER_HLSLI
#define AFTERGLOW_POST_AO_GBUFFER_HLSLI
#include "common/frame.hlsli"

#ifndef GBUFFER_SAMPLES
#define GBUFFER_SAMPLES 1
#endif
#if GBUFFER_SAMPLES > 1
BIND(0) Texture2DMS<float> gDepth;
BIND(1) Texture2DMS<float2> gNormal;
float gbufferDepth(int2 p) { return gDepth.Load(p, 0); }
float3 gbufferNormal(int2 p) { return decodeNormal(gNormal.Load(p, 0)); }
#else
BIND(0) Texture2D<float> gDepth;
BIND(1) Texture2D<float2> gNormal;
float gbufferDepth(int2 p) { return gDepth.Load(int3(p, 0)); }
float3 gbufferNormal(int2 p) { return decodeNormal(gNormal.Load(int3(p, 0))); }
#endif

#endif
