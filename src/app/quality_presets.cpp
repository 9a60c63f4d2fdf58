#include "app/quality_presets.h"

#include <fmt/format.h>

#include "core/error.h"

namespace afterglow::app {

// Each preset sets every knob that trades time for quality, so that a preset means the same
// whatever the scene file chose. TAA is the anti-aliasing of all four (the only one that also
// upscales). None puts MSAA or SSAA under it: each already box-filters the pixel, and TAA's jitter
// filters it again (a 2-pixel tent, measurably softer than either alone: docs/quality-presets.md).
const std::vector<QualityPreset>& qualityPresets() {
    static const std::vector<QualityPreset> presets = {
        {"low",
         "half resolution upscaled by TAA, small soft shadows, short SSR rays, a short bloom pyramid, half-resolution GTAO",
         {"render.aa=none", "render.resolution_scale=0.5", "post.aa=taa", "render.shadow_map_size=512", "render.shadow_pcf=0",
          "ssr.max_steps=16", "ssr.refine=1", "bloom.levels=4", "lens_flare.ghosts=2", "ao.enabled=true", "ao.variant=gtao",
          "ao.half_resolution=true", "ao.slices=1", "ao.steps=3"}},
        {"medium",
         "three-quarter resolution upscaled by TAA, 1024² shadows, SSR at 32 steps, half-resolution GTAO",
         {"render.aa=none", "render.resolution_scale=0.75", "post.aa=taa", "render.shadow_map_size=1024", "render.shadow_pcf=1",
          "ssr.max_steps=32", "ssr.refine=2", "bloom.levels=5", "lens_flare.ghosts=4", "ao.enabled=true", "ao.variant=gtao",
          "ao.half_resolution=true", "ao.slices=2", "ao.steps=4"}},
        {"high",
         "full resolution with TAA, 2048² shadows, SSR at 64 steps, GTAO (the defaults)",
         {"render.aa=none", "render.resolution_scale=1", "post.aa=taa", "render.shadow_map_size=2048", "render.shadow_pcf=2",
          "ssr.max_steps=64", "ssr.refine=4", "bloom.levels=6", "lens_flare.ghosts=4", "ao.enabled=true", "ao.variant=gtao",
          "ao.half_resolution=false", "ao.slices=3", "ao.steps=4"}},
        {"ultra",
         "TAA over 32 jitter phases with a longer history, 4096² shadows, SSR at 128 steps, GTAO with 4 slices of 8 steps",
         {"render.aa=none", "render.resolution_scale=1", "post.aa=taa", "taa.jitter_samples=32", "taa.min_blend=0.05",
          "render.shadow_map_size=4096", "render.shadow_pcf=3", "ssr.max_steps=128", "ssr.refine=8", "bloom.levels=7",
          "lens_flare.ghosts=6", "ao.enabled=true", "ao.variant=gtao", "ao.half_resolution=false", "ao.slices=4", "ao.steps=8"}},
    };
    return presets;
}

const std::vector<std::string>& presetOverrides(const std::string& name) {
    std::vector<std::string> names;
    for (const QualityPreset& p : qualityPresets()) {
        if (p.name == name) return p.overrides;
        names.push_back(p.name);
    }
    throw Error("--preset", fmt::format("no preset '{}' (have: {})", name, fmt::join(names, ", ")));
}

}  // namespace afterglow::app
