#pragma once
// Lighting with ray-traced ambient occlusion: the Embree reference (analysis/raytrace.h) shaped
// as the AO effect shapes its own visibility, for FrameRequest::ambientOcclusion. The study's
// "final, ray-traced ao" and `afterglow render --ao-rays N` use it.
#include "analysis/raytrace.h"
#include "post/ao.h"

namespace afterglow::app {

// R: the visibility with the settings' power and intensity (shaders/post/ao_common.hlsli,
// finalVisibility); G: the same, or 1 without specular occlusion.
Image litVisibility(const analysis::AmbientOcclusionReference& rt, const post::AoSettings& s);

// Traced for `camera` at width × height with `rays` per pixel at the settings' radius, shaped.
Image tracedLitVisibility(const Scene& scene, const Camera& camera, int width, int height, int rays, const post::AoSettings& s);

}  // namespace afterglow::app
