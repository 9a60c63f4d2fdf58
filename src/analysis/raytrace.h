#pragma once
// The ground truth for screen-space reflections: the same scene, materials, lights and camera,
// ray traced on the CPU with Embree 3. For each pixel whose surface is reflective, reflected rays
// are traced about the camera ray's mirror direction with the surface's GGX lobe (kGlossySamples
// importance-sampled normals; a mirror below roughness 0.02), and what each hits is shaded with
// the renderer's own lighting model (emissive + every light with ray-traced shadows + ambient /
// image-based light), or the environment on a miss; so what SSR cannot see (off screen, hidden)
// is there too, and rough surfaces reflect as blurred as their BRDF says.
// The same tracer gives the ambient-occlusion ground truth. Both trace pixel (x, y) through the
// centre of the GPU rasterizer's pixel (x, y), top row first.
#include <vector>

#include "asset/scene.h"

namespace afterglow::analysis {

constexpr int kGlossySamples = 256;  // reflected rays per rough reflective pixel (64 left fireflies of the emissive panels)

struct ReflectionReference {
    Image reflection;  // RGBA32F: reflected radiance, alpha 1 on reflective pixels
    // With bounds, two more from a second draw of rays, independent of the first:
    // the reference again (its difference from `reflection` is the reference's own noise), and
    // what a perfect screen-space tracer sees of those rays: a hit the camera sees, shaded toward
    // the camera (the frame's pixel); any other ray, the environment along it. The error no
    // screen-space method goes below in this view (SSR has only what is on screen).
    Image secondDraw, screenSpaceBound;
    std::vector<float> reflectivity;  // per pixel, 0 where the surface does not reflect
};

ReflectionReference traceReflections(const Scene& scene, const Camera& camera, int width, int height, bool bounds = false);

// Ray-traced ambient occlusion: for each pixel's camera-ray hit, the cosine-weighted fraction of
// the hemisphere about the surface normal whose rays travel `radius` world units without hitting
// anything (a hard cutoff). The ground truth for the screen-space AO variants.
struct AmbientOcclusionReference {
    int width = 0, height = 0;
    std::vector<float> visibility;  // per pixel, row-major, top row first as the GPU's; 1 where the camera ray hits nothing
    std::vector<float> coverage;    // 1 where the camera ray hits a surface, 0 on the sky
};

// raysPerPixel cosine-weighted rays per pixel from a low-discrepancy set, rotated per pixel
// (deterministic: the same output every run, whatever the thread count). Throws Error unless
// radius > 0 and finite, 1 <= raysPerPixel <= 65536 and width, height >= 1.
AmbientOcclusionReference traceAmbientOcclusion(const Scene& scene, const Camera& camera, int width, int height, float radius,
                                                int raysPerPixel);

}  // namespace afterglow::analysis
