#pragma once
// The ground truth for screen-space reflections: the same scene, materials, lights and camera,
// ray traced on the CPU with Embree 3. For each pixel whose surface is reflective, the mirror
// reflection of the camera ray is traced and what it hits is shaded with the renderer's own
// lighting model (emissive + every light with ray-traced shadows + ambient / image-based light),
// or the environment on a miss; so what SSR cannot see (off screen, hidden) is there too.
#include <vector>

#include "asset/scene.h"

namespace afterglow::analysis {

struct ReflectionReference {
    Image reflection;                 // RGBA32F: reflected radiance, alpha 1 on reflective pixels
    std::vector<float> reflectivity;  // per pixel, 0 where the surface does not reflect
};

ReflectionReference traceReflections(const Scene& scene, const Camera& camera, int width, int height);

}  // namespace afterglow::analysis
