#pragma once
// Distance and height fog in HDR, from depth: the light of each surface attenuated by the fog
// between it and the camera and replaced by the fog's colour (a constant, or the environment in
// the view direction, blurred). The first HDR effect, so reflections, bloom and the flare see a
// fogged scene. Exponential in distance; with a height falloff the density also decays
// exponentially with height, and the optical depth along each ray is integrated in closed form.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class FogColorMode { constant, environment };
AFTERGLOW_CHOICE(FogColorMode, "constant", "environment")

struct FogSettings {
    bool enabled = false;
    float density = 0.02f;       // extinction at `height`, per metre: transmittance exp(-density·d) with no falloff
    float heightFalloff = 0.0f;  // per metre: density × exp(-falloff·(y - height)); 0: the same at every height
    float height = 0.0f;         // world y where the density is `density`
    float start = 0.0f;          // metres from the camera before any fog
    float maxOpacity = 1.0f;     // the most the fog hides (1: all of a distant surface)
    FogColorMode colorMode = FogColorMode::constant;
    glm::vec3 color{0.5f, 0.6f, 0.7f};  // HDR, for colour_mode constant
    float environmentBlur = 0.8f;       // environment: the mip of the map (0 sharp .. 1 its smallest)
    bool sky = false;                   // fog the sky too, as if it were `sky_distance` away
    float skyDistance = 1000.0f;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("density", density, 0.0f, 100.0f);
        v.field("height_falloff", heightFalloff, 0.0f, 100.0f);
        v.field("height", height, -1e6f, 1e6f);
        v.field("start", start, 0.0f, 1e6f);
        v.field("max_opacity", maxOpacity, 0.0f, 1.0f);
        v.choice("color_mode", colorMode);
        if (v.when(colorMode == FogColorMode::constant)) v.field("color", color);
        if (v.when(colorMode == FogColorMode::environment)) v.field("environment_blur", environmentBlur, 0.0f, 1.0f);
        v.field("sky", sky);
        if (v.when(sky)) v.field("sky_distance", skyDistance, 0.001f, 1e7f);
    }
};

// The fraction of light that crosses the fog from a point `distance` away along a ray whose
// direction has the world-y component `dirY`, seen from a camera at height `cameraY` (CPU form of
// the shader's, for tests and the study).
float fogTransmittance(const FogSettings& s, float distance, float dirY, float cameraY);

graph::ResourceId addFog(PostContext& pc, graph::ResourceId hdr, const FogSettings& s);

// The registry entry (post/registry.cpp lists it).
Effect fogEffect();

}  // namespace afterglow::post
