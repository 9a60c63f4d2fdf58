#pragma once
// Ambient occlusion, a scene input (Stage::Scene): computed from the G-buffer's depth and normals
// before lighting, which multiplies only its ambient and image-based light by it (never direct
// light). Variants:
//   ssao  the classic normal-oriented hemisphere (Crytek 2007 in its normal-oriented form): points
//         in the hemisphere of `radius` about the normal, each occluded when the depth buffer
//         lies in front of it; a per-pixel rotation from a 4×4 pattern, removed by the blur.
//   gtao  ground-truth AO (Jimenez, Wu, Pesce, Jarabo 2016): per slice of the view, the two
//         horizons found by marching the depth buffer, integrated cosine-weighted against the
//         normal projected into the slice; exact for a height field when nothing is missed.
// Both are followed by a depth- and normal-aware blur, an optional accumulation over jittered
// frames (TAA) and, at half resolution, a depth-aware upsample. The output `ao.visibility`
// (RG16F at the lit image's size) holds in R the visibility of diffuse ambient and IBL light and
// in G the visibility the IBL specular's occlusion is derived from (Lagarde & de Rousiers 2014),
// 1 when specular occlusion is off. Ground truth: ray-traced AO with the same radius
// (analysis/raytrace.h, traceAmbientOcclusion).
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class AoVariant { ssao, gtao };
AFTERGLOW_CHOICE(AoVariant, "ssao", "gtao")

struct AoSettings {
    bool enabled = false;
    AoVariant variant = AoVariant::gtao;
    float radius = 0.5f;     // world units: occluders farther than this do not count
    float intensity = 1.0f;  // 0 leaves the light as it is, 1 applies the visibility fully
    float power = 1.0f;      // visibility^power before intensity: contrast (1 = as measured)
    bool halfResolution = false;
    int denoisePasses = 1;   // depth- and normal-aware 5×5 blurs (0 keeps the noise)
    bool temporal = true;    // accumulate over frames when an effect jitters them (TAA)
    int temporalFrames = 8;  // the longest history: the blend is 1/n up to 1/temporal_frames
    bool specularOcclusion = true;
    struct Ssao {
        int samples = 16;    // points in the hemisphere per pixel
        float bias = 0.02f;  // view units an occluder must lie in front of a point
    } ssao;
    struct Gtao {
        int slices = 3;          // directions in the screen per pixel
        int steps = 4;           // depth samples per side of each slice
        float falloff = 0.25f;   // fraction of the radius over which an occluder's weight fades to 0 (0: hard cutoff)
        float thickness = 0.0f;  // 0: every occluder is solid behind; toward 1 thin ones let the horizon fall back
    } gtao;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("radius", radius, 0.001f, 1000.0f);
        v.field("intensity", intensity, 0.0f, 1.0f);
        v.field("power", power, 0.1f, 8.0f);
        v.field("half_resolution", halfResolution);
        v.field("denoise_passes", denoisePasses, 0, 4);
        v.field("temporal", temporal);
        v.field("temporal_frames", temporalFrames, 1, 64);
        v.field("occlude_specular", specularOcclusion);
        if (v.when(variant == AoVariant::ssao)) v.field("samples", ssao.samples, 1, 64);
        if (v.when(variant == AoVariant::ssao)) v.field("bias", ssao.bias, 0.0f, 10.0f);
        if (v.when(variant == AoVariant::gtao)) v.field("slices", gtao.slices, 1, 16);
        if (v.when(variant == AoVariant::gtao)) v.field("steps", gtao.steps, 1, 32);
        if (v.when(variant == AoVariant::gtao)) v.field("falloff", gtao.falloff, 0.0f, 1.0f);
        if (v.when(variant == AoVariant::gtao)) v.field("thickness", gtao.thickness, 0.0f, 1.0f);
    }
};

// Adds the passes on a scene-input frame (pc.frame: the G-buffer); returns "ao.visibility".
graph::ResourceId addAo(PostContext& pc, graph::ResourceId previous, const AoSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect aoEffect();

}  // namespace afterglow::post
