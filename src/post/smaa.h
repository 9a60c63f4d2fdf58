#pragma once
// SMAA 1x after tone mapping (Jimenez, Echevarria, Sousa, Gutierrez 2012, "SMAA: Enhanced
// Subpixel Morphological Antialiasing"): morphological anti-aliasing in three passes. Edges
// (luma or colour differences with local contrast adaptation), then per edge pixel the
// blending weights of the revectorised silhouette — the line of edges is followed to its ends,
// diagonals first, and the crossing edges there with the two distances index a precomputed
// area texture (post/smaa_textures.h) — then each pixel is mixed with its neighbours by those
// weights. It only touches pixels on edge lines whose shape it recognised; one-pixel strokes
// (text) keep most of their contrast, their free ends rounded as the reference rounds them.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class SmaaEdges { luma, color };
AFTERGLOW_CHOICE(SmaaEdges, "luma", "color")

struct SmaaSettings {
    bool enabled = false;
    SmaaEdges variant = SmaaEdges::luma;  // what an edge is a difference of
    float threshold = 0.1f;               // least difference that is an edge (0.05: nearly all, 0.2: strong ones only)
    int maxSearchSteps = 16;              // orthogonal search, steps of 2 pixels each way
    bool diagonalDetection = true;        // recognise one-pixel staircases as diagonal lines
    int maxSearchStepsDiag = 8;           // diagonal search, pixels each way
    int cornerRounding = 25;              // percent of the blending sharp corners keep
    // An edge is dropped where a neighbouring one is this many times stronger.
    float localContrastAdaptation = 2.0f;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.choice("variant", variant);
        v.field("threshold", threshold, 0.01f, 0.5f);
        v.field("max_search_steps", maxSearchSteps, 0, 112);
        v.field("diagonals", diagonalDetection);
        if (v.when(diagonalDetection)) v.field("max_diag_steps", maxSearchStepsDiag, 0, 20);
        v.field("corner_rounding", cornerRounding, 0, 100);
        v.field("local_contrast", localContrastAdaptation, 1.0f, 10.0f);
    }
};

graph::ResourceId addSmaa(PostContext& pc, graph::ResourceId ldr, const SmaaSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect smaaEffect();

}  // namespace afterglow::post
