#pragma once
// A tiny study suite for the sharding and Slurm tests: two scenes (three camera views) small
// enough to study in seconds, and what "the same report" means when comparing two runs.
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "core/settings.h"

namespace afterglow::test {

inline const char* kBoxes = R"({
  "models": [{"shape": "plane", "scale": 8, "material": {"roughness": 0.3}},
             {"shape": "box", "position": [0, 0.5, 0], "material": {"base_color": [0.8, 0.2, 0.1]}},
             {"shape": "sphere", "position": [1.2, 0.4, 0.5], "scale": 0.8, "material": {"emissive": [4, 4, 4]}}],
  "lights": [{"type": "directional", "direction": [0.3, -1, 0.4], "intensity": 2}],
  "environment": {"color": [0.2, 0.25, 0.3]},
  "cameras": [{"name": "front", "position": [0, 1.5, -4], "target": [0, 0.5, 0]},
              {"name": "side", "position": [3, 1, -1], "target": [0, 0.5, 0.3], "fov": 60}],
  "render": {"shadow_map_size": 256}})";

inline const char* kCorner = R"({
  "models": [{"shape": "box", "position": [0, -0.1, 0], "scale": [4, 0.2, 4]},
             {"shape": "box", "position": [0, 1, 1], "scale": [4, 2, 0.2]},
             {"shape": "sphere", "position": [0.3, 0.4, 0.4], "scale": 0.8}],
  "lights": [{"type": "directional", "direction": [0.5, -1, 0.6], "intensity": 1.5}],
  "environment": {"color": [0.5, 0.55, 0.6]},
  "camera": {"position": [0.5, 1.2, -2.5], "target": [0, 0.5, 0.5]},
  "post": {"ao": {"enabled": true, "radius": 0.5}}})";

// Every image of the page, in order.
inline std::vector<std::string> pageImages(const std::filesystem::path& html) {
    std::ifstream in(html);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> out;
    std::regex uri("data:image/png;base64,[A-Za-z0-9+/=]+");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), uri); it != std::sregex_iterator(); ++it) out.push_back(it->str());
    return out;
}

// The entries without what a second run may change (times).
inline Json measuredEntries(const std::filesystem::path& resultsJson) {
    std::ifstream in(resultsJson);
    Json j = Json::parse(in), out = Json::array();
    for (Json e : j["entries"]) {
        e.erase("gpu_ms");
        e.erase("passes");
        for (const char* k : {"cpu_ms", "ao_ms", "effect_ms"})
            if (e["settings"].is_object()) e["settings"].erase(k);
        out.push_back(e);
    }
    return out;
}

// Writes boxes.json (two named cameras) and corner.json (one, AO on) into `dir`; returns their
// paths, space-separated, for a command line.
inline std::string writeTinySuite(const std::filesystem::path& dir) {
    std::ofstream(dir / "boxes.json") << kBoxes;
    std::ofstream(dir / "corner.json") << kCorner;
    return (dir / "boxes.json").string() + " " + (dir / "corner.json").string();
}

}  // namespace afterglow::test
