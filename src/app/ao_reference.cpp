#include "app/ao_reference.h"

#include <algorithm>
#include <cmath>

namespace afterglow::app {

Image litVisibility(const analysis::AmbientOcclusionReference& rt, const post::AoSettings& s) {
    Image img;
    img.type = Image::Type::F32;
    img.width = rt.width;
    img.height = rt.height;
    img.f32.resize(rt.visibility.size() * 4);
    for (size_t i = 0; i < rt.visibility.size(); ++i) {
        float v = 1.0f + (std::pow(std::clamp(rt.visibility[i], 0.0f, 1.0f), s.power) - 1.0f) * s.intensity;
        img.f32[i * 4 + 0] = v;
        img.f32[i * 4 + 1] = s.specularOcclusion ? v : 1.0f;
        img.f32[i * 4 + 3] = 1.0f;
    }
    return img;
}

Image tracedLitVisibility(const Scene& scene, const Camera& camera, int width, int height, int rays, const post::AoSettings& s) {
    return litVisibility(analysis::traceAmbientOcclusion(scene, camera, width, height, s.radius, rays), s);
}

}  // namespace afterglow::app
