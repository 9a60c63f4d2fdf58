// The built-in `demo` scene: the thesis's scene (a textured Utah teapot, a small emissive cube
// marking the point light at (1.5, 2, 0), a reflective floor, camera from -Z) made richer so
// every post-process has something to act on: spheres of varying roughness, glTF models from
// assimp-testmodels, bright emissive panels and an HDR sky from blender-data.
#include "asset/scene.h"

namespace afterglow {

static const char* kModels = "/usr/share/assimp/models";
static const char* kSkies = "/usr/share/blender/datafiles/studiolights/world";

Json demoSceneDocument() {
    std::string models = kModels, skies = kSkies;
    Json spheres = Json::array();
    // A row in front of the teapot, leaving it in view; roughness rises left to right on screen.
    const double xs[5] = {4.3, 3.0, 0.0, -3.0, -4.3}, zs[5] = {-3.5, -3.5, -5.5, -3.5, -3.5}, ss[5] = {0.8, 0.8, 0.5, 0.8, 0.8};
    for (int i = 0; i < 5; ++i) {
        float rough = 0.05f + 0.2f * float(i);
        spheres.push_back(
            {{"shape", "sphere"},
             {"position", {xs[i], ss[i] / 2, zs[i]}},
             {"scale", ss[i]},
             {"material", {{"base_color", {0.95, 0.64, 0.54}}, {"metallic", 1.0}, {"roughness", rough}, {"reflectivity", 1.0 - rough}}}});
    }
    Json models_ = Json::array({
        // The teapot: Blinn-Phong, the thesis's shading, with a texture.
        {{"path", models + "/Collada/teapot_instancenodes.DAE"},
         {"node", "Teapot01-node"},
         {"origin", "bottom_center"},
         {"position", {0.0, 0.0, 0.0}},
         {"rotation", {0.0, 200.0, 0.0}},
         {"scale", 0.9},
         {"material",
          {{"model", "blinn_phong"},
           {"base_color", {1.0, 1.0, 1.0}},
           {"shininess", 32.0},
           {"specular", 1.0},
           {"base_color_texture", models + "/OBJ/wal67ar_small.jpg"}}}},
        // The floor: a dark, smooth, reflective slab.
        {{"shape", "box"},
         {"position", {0.0, -0.1, 0.0}},
         {"scale", {16.0, 0.2, 16.0}},
         {"material", {{"base_color", {0.05, 0.05, 0.06}}, {"roughness", 0.15}, {"metallic", 0.0}, {"reflectivity", 0.8}}}},
        // The light marker: small emissive cube at the thesis's light position.
        {{"shape", "box"},
         {"position", {1.5, 2.0, 0.0}},
         {"scale", 0.25},
         {"material", {{"base_color", {1.0, 0.9, 0.7}}, {"emissive", {1.0, 0.85, 0.6}}, {"emissive_strength", 40.0}}}},
        // glTF models.
        {{"path", models + "/glTF2/BoxTextured-glTF/BoxTextured.gltf"}, {"position", {2.8, 0.5, 1.5}}, {"rotation", {0.0, 30.0, 0.0}}},
        {{"path", models + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"},
         {"position", {-3.2, 0.8, 1.5}},
         {"scale", 0.0035},
         {"rotation", {0.0, 40.0, 0.0}}},
        // Bright emissive panels behind the scene, for bloom and the flare.
        {{"shape", "box"},
         {"position", {-2.5, 2.2, 6.5}},
         {"scale", {2.5, 0.25, 0.05}},
         {"material", {{"base_color", {0.0, 0.0, 0.0}}, {"emissive", {0.5, 0.8, 1.0}}, {"emissive_strength", 25.0}}}},
        {{"shape", "box"},
         {"position", {4.5, 2.8, 6.5}},
         {"scale", {0.3, 2.5, 0.05}},
         {"material", {{"base_color", {0.0, 0.0, 0.0}}, {"emissive", {1.0, 0.4, 0.2}}, {"emissive_strength", 25.0}}}},
    });
    for (auto& s : spheres) models_.push_back(s);
    return {
        {"name", "demo"},
        {"models", models_},
        {"lights",
         {{{"type", "point"}, {"position", {1.5, 2.0, 0.0}}, {"color", {1.0, 0.9, 0.75}}, {"intensity", 12.0}},
          {{"type", "directional"}, {"direction", {-0.4, -1.0, 0.5}}, {"color", {1.0, 0.95, 0.9}}, {"intensity", 2.5}, {"shadow", true}}}},
        {"environment", {{"path", skies + "/sunset.exr"}, {"intensity", 0.6}}},
        // f/0.1 (a 0.29 m aperture at 29 mm): a miniature's depth of field, so that post.dof shows in
        // a scene ten metres deep (at f/2.8 its circles of confusion are under a pixel).
        {"camera", {{"position", {0.0, 2.2, -10.0}}, {"target", {0.0, 0.6, 0.0}}, {"fov", 45.0}, {"aperture", 0.1}}},
        // The floor's top (y = 0) as a planar reflection: SSR takes the floor's whole reflection
        // from the mirrored view, which also holds what the camera cannot see.
        {"render", {{"aa", "msaa"}, {"msaa_samples", 4}, {"planar_reflection", true}}},
        // Ambient occlusion, so that the objects sit on the floor (off by default elsewhere).
        {"post", {{"ao", {{"enabled", true}}}}},
    };
}

}  // namespace afterglow
