#pragma once
// Screen-space reflections: `linear` (the thesis's fixed-step view-space march), `dda` (McGuire &
// Mara 2014 screen-space DDA) or `hiz` (a hierarchical march over the closest-depth pyramid,
// Uludag 2014), glossy by a cone into the colour pyramid or by rays drawn from the GGX lobe,
// composited by the BRDF or the thesis's mirror blend.
#include <string>

#include "core/ggx.h"
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class SsrVariant { linear, dda, hiz };
AFTERGLOW_CHOICE(SsrVariant, "linear", "dda", "hiz")
// How the reflection enters the image. `brdf`: it replaces the environment's specular light that
// lighting added, with the same split-sum weight (lighting's outSpecular), blended with the
// environment by the trace's confidence: nothing hit, nothing changes. `mirror` (the thesis's):
// the image lerped toward the reflection by the material's reflectivity.
enum class SsrComposite { brdf, mirror };
AFTERGLOW_CHOICE(SsrComposite, "brdf", "mirror")

// How rough surfaces blur what they reflect. `cone` (Uludag 2014): one ray along the mirror
// direction, its hit read from the colour pyramid at the width of the GGX lobe there; no noise,
// but a bright thing spreads only as far as its mirror image. `stochastic` (Stachowiak 2015): one
// ray per pixel drawn from the GGX lobe, and a resolve that averages the rays of the pixels
// around, each weighted by the pixel's own lobe: bright hits streak as far as the lobe reaches,
// with noise that TAA's accumulation (the pattern turns every frame under it) takes away. `auto`:
// stochastic where an effect accumulates frames (TAA), else cone, so a still frame has no noise.
enum class SsrGlossy { automatic, cone, stochastic };
AFTERGLOW_CHOICE(SsrGlossy, "auto", "cone", "stochastic")

// The linear march's step is `stride` × this many view units: the thesis's step was 0.05, and
// `stride` counts in it so that the two variants' default of 1 means "the method's own unit".
inline constexpr float kLinearStrideUnit = 0.05f;

// Glossy reflections read the colour pyramid over a cone about the mirror ray whose half-angle
// has tangent kGlossyConeSlope·α (core/ggx.h).
// Levels of the colour pyramid: a footprint of 2^7 = 128 pixels is as blurred as a screen-space
// hit is worth; wider lobes are the environment's.
inline constexpr uint32_t kColorPyramidLevels = 8;

struct SsrSettings {
    bool enabled = true;
    SsrVariant variant = SsrVariant::hiz;
    SsrComposite composite = SsrComposite::brdf;
    int maxSteps = 64;
    float stride = 1.0f;     // linear: view-space step in units of kLinearStrideUnit; dda: pixels per step
    float thickness = 0.3f;  // how far behind the depth buffer a hit may lie (view units)
    // A closed object thinner than `thickness` where the ray passes is only as deep as its back
    // faces say (render/back_depth.hlsl): a ray just behind a ball's flank goes on instead of
    // hitting it, so its reflection grows no shoulders at the contact with a mirror floor.
    bool backFaces = true;
    float maxDistance = 30.0f;  // ray length (view units)
    float strength = 1.0f;      // brdf: multiplies the reflection's weight; mirror: the material's reflectivity
    // Rough surfaces reflect the colour pyramid at the width of their GGX lobe's cone where the
    // ray hit (Uludag 2014's cone trace) instead of the sharp hit, and keep their confidence
    // (the sharp hit fades with roughness): blurred as the BRDF says, one ray per pixel, no noise.
    bool glossy = true;
    SsrGlossy glossyMethod = SsrGlossy::automatic;
    // stochastic: the resolve averages `resolve_rays` rays (the pixel's own and its neighbours')
    // within `resolve_radius` pixels, or fewer where the lobe spreads less on screen.
    int resolveRadius = 3;
    int resolveRays = 16;
    // Also write ssr.hits (RGBA16F): per pixel the hit's pixel position (x, y; -1 on a miss), the
    // trace's steps (depth fetches) and its confidence, for the debug view, the study and tests.
    bool statistics = false;
    struct Dda {
        float jitter = 1.0f;  // per-pixel start offset (0..1 of a step)
        int refine = 4;       // binary refinement steps
    } dda;
    struct Hiz {
        int levels = 8;  // depth pyramid levels: the largest empty cell skipped in one step is 2^(levels-1) pixels
    } hiz;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.choice("composite", composite);
        v.field("max_steps", maxSteps, 1, 4096);
        if (v.when(variant != SsrVariant::hiz)) v.field("stride", stride, 0.01f, 64.0f);
        v.field("thickness", thickness, 0.0f, 100.0f);
        v.field("back_faces", backFaces);
        v.field("max_distance", maxDistance, 0.01f, 1e5f);
        if (v.when(variant == SsrVariant::dda)) v.field("jitter", dda.jitter, 0.0f, 1.0f);
        if (v.when(variant == SsrVariant::dda)) v.field("refine", dda.refine, 0, 16);
        if (v.when(variant == SsrVariant::hiz)) v.field("levels", hiz.levels, 1, 12);
        v.field("glossy", glossy);
        if (v.when(glossy)) v.choice("glossy_method", glossyMethod);
        if (v.when(glossy && glossyMethod != SsrGlossy::cone)) v.field("resolve_radius", resolveRadius, 0, 8);
        if (v.when(glossy && glossyMethod != SsrGlossy::cone)) v.field("resolve_rays", resolveRays, 1, 64);
        v.field("statistics", statistics);
        v.field("strength", strength, 0.0f, 1.0f);
    }
};

// Whether the glossy reflection is stochastic in a frame that does (or does not) accumulate.
bool stochasticGlossy(const SsrSettings& s, bool accumulates);

// The frames an accumulating effect averages: TAA's default min_blend of 0.1 averages a still
// pixel's first 10 frames evenly (post/taa.h).
inline constexpr int kAccumulatedFrames = 10;
// The rays a stochastic pixel's reflection averages: the resolve's, times the frames accumulated.
// Each ray is blurred over its share of the lobe, the solid angle 1/(this · pdf).
int raysAveraged(const SsrSettings& s, bool accumulates);

struct SsrOutputs {
    graph::ResourceId hdr = -1;   // composited image
    graph::ResourceId mask = -1;  // ssr.reflection: rgb reflection, a confidence
    graph::ResourceId hits = -1;  // with statistics: hit pixel x, y, steps, confidence
};

SsrOutputs addSsr(PostContext& pc, graph::ResourceId hdr, const SsrSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect ssrEffect();

}  // namespace afterglow::post
