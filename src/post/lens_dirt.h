#pragma once
// Lens dirt: smudges and dust on the front element, lit only where bright light crosses them. A
// texture that modulates what bloom and the screen-space lens flare add (as Unreal's bloom dirt
// mask and Filament's lens dirt do): their light × (1 + intensity × dirt). Both effects visit it
// as their own `dirt_intensity` and `dirt_texture` settings.
#include <cstdint>
#include <vector>

#include "core/settings.h"
#include "post/effect.h"

namespace afterglow::post {

struct LensDirt {
    float intensity = 0.0f;  // 0: no dirt
    FilePath texture;        // an image (its luminance); empty: a procedural one

    template <class V>
    void visit(V& v) {
        v.field("dirt_intensity", intensity, 0.0f, 100.0f);
        if (v.when(intensity > 0.0f)) v.field("dirt_texture", texture);
    }
};

// The dirt image imported into the frame's graph as `name` (created on first use, kept by PostState).
graph::ResourceId importLensDirt(PostContext& pc, const LensDirt& dirt, const std::string& name);

// The procedural dirt: soft round smudges of many sizes and a few streaks, RGBA8, the same on
// every run (a fixed seed).
std::vector<uint8_t> proceduralLensDirt(uint32_t width, uint32_t height);

}  // namespace afterglow::post
