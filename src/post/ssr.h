#pragma once
// Screen-space reflections: `linear` (the thesis's fixed-step view-space march) or `dda`
// (McGuire & Mara 2014 screen-space DDA), composited into HDR by the material's reflectivity.
#include <string>

#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class SsrVariant { linear, dda };
AFTERGLOW_CHOICE(SsrVariant, "linear", "dda")
// How the reflection enters the image. `brdf`: it replaces the environment's specular light that
// lighting added, with the same split-sum weight (lighting's outSpecular), blended with the
// environment by the trace's confidence: nothing hit, nothing changes. `mirror` (the thesis's):
// the image lerped toward the reflection by the material's reflectivity.
enum class SsrComposite { brdf, mirror };
AFTERGLOW_CHOICE(SsrComposite, "brdf", "mirror")

// The linear march's step is `stride` × this many view units: the thesis's step was 0.05, and
// `stride` counts in it so that the two variants' default of 1 means "the method's own unit".
inline constexpr float kLinearStrideUnit = 0.05f;

struct SsrSettings {
    bool enabled = true;
    SsrVariant variant = SsrVariant::dda;
    SsrComposite composite = SsrComposite::brdf;
    int maxSteps = 64;
    float stride = 1.0f;        // linear: view-space step in units of kLinearStrideUnit; dda: pixels per step
    float thickness = 0.3f;     // how far behind the depth buffer a hit may lie (view units)
    float maxDistance = 30.0f;  // ray length (view units)
    float strength = 1.0f;      // brdf: multiplies the reflection's weight; mirror: the material's reflectivity
    struct Dda {
        float jitter = 1.0f;  // per-pixel start offset (0..1 of a step)
        int refine = 4;       // binary refinement steps
    } dda;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.choice("composite", composite);
        v.field("max_steps", maxSteps, 1, 4096);
        v.field("stride", stride, 0.01f, 64.0f);
        v.field("thickness", thickness, 0.0f, 100.0f);
        v.field("max_distance", maxDistance, 0.01f, 1e5f);
        if (v.when(variant == SsrVariant::dda)) v.field("jitter", dda.jitter, 0.0f, 1.0f);
        if (v.when(variant == SsrVariant::dda)) v.field("refine", dda.refine, 0, 16);
        v.field("strength", strength, 0.0f, 1.0f);
    }
};

struct SsrOutputs {
    graph::ResourceId hdr = -1;   // composited image
    graph::ResourceId mask = -1;  // rgb reflection, a confidence
};

SsrOutputs addSsr(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect ssrEffect();

}  // namespace afterglow::post
