#pragma once
// The demo's frame on a light scene, for tests whose fact is about the frame's machinery (memory
// across frames or resizes, hot reload, the bench report's shape) and not about the demo's own
// models: the same render block (MSAA 4×, planar reflection) and post chain (AO on, every other
// effect as it defaults), a shadowing sun, a point light for the flare, emissive panels for
// bloom, a glossy floor for SSR; but a few hundred triangles and a 256² shadow map. On lavapipe
// a frame of it costs a few milliseconds where the demo's costs 60-90 ms at any size, because the
// demo's cost there is its models' vertices and its 2048² shadow map (issue 40).
#include <filesystem>
#include <fstream>
#include <string>

namespace afterglow::test {

inline const char* kLightDemo = R"({
  "models": [{"shape": "plane", "scale": 10, "material": {"roughness": 0.1, "reflectivity": 0.8}},
             {"shape": "box", "position": [0, 0.5, 0], "material": {"base_color": [0.8, 0.3, 0.1], "roughness": 0.4}},
             {"shape": "sphere", "position": [1.5, 0.5, 1], "material": {"metallic": 1, "roughness": 0.2}},
             {"shape": "box", "position": [-2, 1.5, 3], "scale": [0.3, 2, 0.05], "material": {"emissive": [1, 0.4, 0.2], "emissive_strength": 25}}],
  "lights": [{"type": "point", "position": [1.5, 2, 0], "intensity": 12},
             {"type": "directional", "direction": [-0.4, -1, 0.5], "intensity": 2.5, "shadow": true}],
  "environment": {"color": [0.3, 0.35, 0.45]},
  "camera": {"position": [0, 2, -6], "target": [0, 0.5, 0], "aperture": 0.1},
  "render": {"aa": "msaa", "msaa_samples": 4, "planar_reflection": true, "shadow_map_size": 256},
  "post": {"ao": {"enabled": true}}})";

// Writes the light demo to `dir`/light-demo.json and returns that path.
inline std::string writeLightDemo(const std::filesystem::path& dir) {
    std::filesystem::path p = dir / "light-demo.json";
    std::ofstream(p) << kLightDemo;
    return p.string();
}

}  // namespace afterglow::test
