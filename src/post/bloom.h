#pragma once
// Bloom: `gaussian` (the thesis's bright pass + separable 9-tap Gaussian, added) or `pyramid`
// (Jimenez 2014 downsample/upsample chain, blended in HDR).
#include <string>

#include "post/effect.h"
#include "post/lens_dirt.h"
#include "post/registry.h"

namespace afterglow::post {

enum class BloomVariant { gaussian, pyramid };
AFTERGLOW_CHOICE(BloomVariant, "gaussian", "pyramid")

// The JSON keys stay flat (`bloom.levels`, as documented); fields only one variant reads live in
// that variant's struct. `threshold`, `intensity` and `radius` both read, with the meaning each
// comment gives.
struct BloomSettings {
    bool enabled = true;
    BloomVariant variant = BloomVariant::pyramid;
    float threshold = 1.0f;   // gaussian: luminance threshold (the thesis's 0.7 on LDR); pyramid: soft-knee start
    float intensity = 0.08f;  // pyramid: blend factor; gaussian: added weight (the thesis's 1)
    float radius = 1.0f;      // pyramid: upsample tent radius (texels); gaussian: tap spacing (texels)
    struct Pyramid {
        float knee = 0.5f;  // soft-knee width (0 = hard)
        int levels = 6;     // number of half-resolution levels
    } pyramid;
    struct Gaussian {
        int iterations = 2;  // H+V blur repeats (widen the radius)
    } gaussian;
    LensDirt dirt;  // the bloom's light × (1 + dirt_intensity × dirt)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("threshold", threshold, 0.0f, 1e4f);
        if (v.when(variant == BloomVariant::pyramid)) v.field("knee", pyramid.knee, 0.0f, 1e4f);
        v.field("intensity", intensity, 0.0f, 100.0f);
        if (v.when(variant == BloomVariant::pyramid)) v.field("levels", pyramid.levels, 1, 12);
        v.field("radius", radius, 0.0f, 16.0f);
        if (v.when(variant == BloomVariant::gaussian)) v.field("iterations", gaussian.iterations, 1, 64);
        dirt.visit(v);
    }
};

graph::ResourceId addBloom(PostContext& pc, graph::ResourceId hdr, const BloomSettings& s);

// The `gaussian` settings whose halo has the same RMS width as `pyramid`'s, for comparing the two
// at a matched radius (same threshold and intensity; see the constant's comment for its origin).
BloomSettings matchedGaussian(const BloomSettings& pyramid);

// The registry entry (post/registry.cpp lists it).
Effect bloomEffect();

}  // namespace afterglow::post
