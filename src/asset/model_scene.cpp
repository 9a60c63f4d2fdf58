// A model file given where a scene is expected (`afterglow view model.gltf`): a scene around it,
// with a sun, a sky and a camera framing it, as model viewers open files. Any path that does not
// end in .json is taken as a model (a .gltf is JSON too, but not a scene file).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "asset/scene.h"
#include "core/log.h"

namespace afterglow {

namespace fs = std::filesystem;

// The demo's sky (blender-data, a dependency in ./run); a plain sky colour if it is missing.
static const char* kDefaultSky = "/usr/share/blender/datafiles/studiolights/world/sunset.exr";

bool isModelPath(const std::string& fileOrBuiltin) {
    if (fileOrBuiltin == "demo") return false;
    std::string ext = fs::path(fileOrBuiltin).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext != ".json";
}

Json modelSceneDocument(const std::string& model) {
    std::error_code ec;
    fs::path abs = fs::absolute(model, ec);
    Json env = fs::exists(kDefaultSky, ec) ? Json{{"path", kDefaultSky}, {"intensity", 0.6}}
                                           : Json{{"color", {0.5, 0.6, 0.75}}, {"intensity", 1.0}};
    return {
        {"name", fs::path(model).filename().string()},
        {"models", {{{"path", (ec ? fs::path(model) : abs).string()}}}},
        {"lights",
         {{{"type", "directional"}, {"direction", {-0.4, -1.0, 0.5}}, {"color", {1.0, 0.95, 0.9}}, {"intensity", 2.5}, {"shadow", true}}}},
        {"environment", env},
    };
}

// The camera from the front (-Z), a little above, at the distance where the bounding sphere
// fills the vertical field of view with 10% to spare; near and far planes around it.
void frameModel(Scene& s) {
    glm::vec3 lo = s.boundsMin(), hi = s.boundsMax();
    glm::vec3 centre = (lo + hi) * 0.5f;
    float radius = std::max(0.5f * glm::length(hi - lo), 1e-4f);
    float distance = 1.1f * radius / std::sin(glm::radians(s.camera.fov * 0.5f));
    glm::vec3 dir = glm::normalize(glm::vec3(0.0f, 0.35f, -1.0f));
    s.camera.target = centre;
    s.camera.position = centre + dir * distance;
    s.camera.lens.focusDistance = distance;  // the model's centre is in focus
    s.camera.zNear = std::max(distance - 2.0f * radius, distance * 1e-3f) * 0.5f;
    s.camera.zFar = (distance + radius) * 4.0f;
}

// No light and no environment: only emissive surfaces will show.
void warnIfUnlit(const Scene& s, const std::string& file) {
    bool sky = !s.environment.path.empty() || glm::length(s.environment.color) * s.environment.intensity > 0.0f;
    bool lit = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.intensity > 0.0f; });
    if (!sky && !lit)
        log::warn("{}: the scene has no light with intensity and no environment: only emissive surfaces will show",
                  file.empty() ? "scene" : file);
}

}  // namespace afterglow
