#pragma once
// Lateral chromatic aberration: each wavelength magnified slightly differently about the image
// centre, so colours separate toward the edges, integrated over a few spectral samples. In HDR,
// after the lens flare (a lens effect on the light that reaches the sensor).
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

struct ChromaticAberrationSettings {
    bool enabled = false;
    float amount = 3.0f;  // pixels between the red and blue images at the corners (0 at the centre)
    int samples = 3;      // spectral samples from red to blue (3: one per channel)

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("amount", amount, 0.0f, 64.0f);
        v.field("samples", samples, 3, 16);
    }
};

graph::ResourceId addChromaticAberration(PostContext& pc, graph::ResourceId hdr, const ChromaticAberrationSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect chromaticAberrationEffect();

}  // namespace afterglow::post
