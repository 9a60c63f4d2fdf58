#pragma once
// The scene as the renderer consumes it: triangle meshes, materials, textures, instances,
// lights, environment, camera and the settings of the frame. Loaded from a scene file
// (docs/scene-format.md) or built in (`demo`).
#include <filesystem>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "asset/animation.h"
#include "asset/image.h"
#include "core/limits.h"
#include "core/settings.h"

namespace afterglow {

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec4 tangent;  // xyz tangent, w = handedness of the bitangent
    glm::vec2 uv;
};

struct Mesh {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangles; every vertex stored once
    int material = 0;
    std::string name;
};

// How a texture is sampled: glTF's sampler (wrapS/wrapT, magFilter/minFilter), or what another
// format's importer reports (assimp's mapping modes). The default is glTF's: repeat, trilinear.
struct TextureSampler {
    enum class Wrap { Repeat, MirroredRepeat, Clamp };
    enum class Mip { Linear, Nearest, None };  // None: glTF's NEAREST / LINEAR minification, base level only
    Wrap wrapU = Wrap::Repeat, wrapV = Wrap::Repeat;
    bool nearestMag = false, nearestMin = false;
    Mip mip = Mip::Linear;
    bool operator==(const TextureSampler&) const = default;
};

// A texture and the colour space its role implies (base colour and emissive are sRGB, data maps
// such as normals or roughness are linear).
struct Texture {
    std::string key;  // file path or "<model>#embedded:N", used to share textures
    Image image;
    bool srgb = true;
    TextureSampler sampler;
};

enum class ShadingModel { BlinnPhong = 0, MetallicRoughness = 1 };

struct Material {
    ShadingModel model = ShadingModel::MetallicRoughness;
    glm::vec4 baseColor{1.0f};
    glm::vec3 emissive{0.0f};  // linear HDR radiance added on top of lighting
    float roughness = 0.5f;    // GGX perceptual roughness
    float metallic = 0.0f;
    float specular = 1.0f;      // Blinn-Phong: strength of the specular term (Ks)
    float shininess = 32.0f;    // Blinn-Phong exponent (Ns); the thesis's 32
    float reflectivity = 0.0f;  // how much screen-space reflection applies (0..1)
    bool alphaMask = false;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    int baseColorTex = -1, normalTex = -1, metalRoughTex = -1, occlusionTex = -1, emissiveTex = -1, specularTex = -1;
    std::string name;
};

struct Instance {
    int mesh = 0;
    glm::mat4 transform{1.0f};
};

struct Light {
    enum class Type { Directional, Point, Spot };
    Type type = Type::Point;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // where the light shines (directional, spot)
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;                            // 0 = no cut-off; else a smooth window to zero at this distance
    bool inverseSquare = true;                     // physically based falloff; false = the thesis's "no attenuation"
    float innerAngle = 20.0f, outerAngle = 30.0f;  // spot cone half-angles, degrees
    bool shadow = false;                           // directional lights only: a shadow map
};

struct Environment {
    std::string path;       // equirect HDR (EXR/HDR); empty = uniform colour
    glm::vec3 color{0.0f};  // uniform sky radiance when no map
    float intensity = 1.0f;
    float rotation = 0.0f;   // degrees about +Y
    bool background = true;  // draw the sky behind geometry
    bool ibl = true;         // image-based ambient (irradiance + prefiltered specular)
    Image image;             // loaded map
};

// A physical camera's lens and shutter: what depth of field, motion blur and the camera exposure
// read. The pose (position, target, FOV) moves along camera paths; the lens stays the scene's.
struct Lens {
    float sensorHeight = 24.0f;     // mm (24: full frame); with the FOV, gives the focal length
    float focalLength = 0.0f;       // mm; the FOV's on the sensor when the scene file gives none
    float aperture = 2.8f;          // f-number N: the aperture's diameter is focal length / N
    float focusDistance = 0.0f;     // metres along the view axis; by default the distance to the target
    float shutter = 1.0f / 120.0f;  // seconds the shutter is open (half a frame at 60 fps)
    float iso = 100.0f;             // sensitivity, for the camera exposure (EV100)
    // The aperture's diameter in metres.
    float apertureDiameter() const { return focalLength * 1e-3f / aperture; }
    // EV100 of this aperture, shutter and ISO (Lagarde & de Rousiers 2014, "Moving Frostbite to
    // PBR", eq. 20): log2(N² / t · 100 / S).
    float ev100() const;
};

struct Camera {
    glm::vec3 position{0.0f, 0.0f, -10.0f};  // the thesis's camera
    glm::vec3 target{0.0f};
    float fov = 45.0f;  // vertical, degrees
    float zNear = 0.1f, zFar = 1000.0f;
    Lens lens;
};

// One of a scene file's cameras: "camera" and each entry of "cameras", by name.
struct NamedCamera {
    std::string name;
    Camera camera;
};

// The FOV (vertical, degrees) of a focal length on a sensor of this height (both mm), and back.
float fovOfFocalLength(float focalLengthMm, float sensorHeightMm);
float focalLengthOfFov(float fovDegrees, float sensorHeightMm);

// Geometric anti-aliasing of the scene passes.
enum class AntiAliasing { none, ssaa, msaa };
AFTERGLOW_CHOICE(AntiAliasing, "none", "ssaa", "msaa")
// The image-based specular light: `ggx`, the split sum (Karis 2013: the map prefiltered with GGX
// per roughness, and a DFG table made by render/specular_ibl.cpp); `box`, the earlier box-filtered mip
// chain read by roughness with Karis 2014's analytic fit of the DFG term.
enum class IblSpecular { ggx, box };
AFTERGLOW_CHOICE(IblSpecular, "ggx", "box")
// How the scene's surfaces reach the G-buffer (render/geometry_path.h): `gbuffer`, hardware
// raster writing every target (the reference); `visibility`, hardware raster of depth and a
// triangle id, then a compute pass that rebuilds the surface from the triangle; `compute`, the
// same id and depth from a rasterizer in compute shaders. `auto` picks per device.
enum class Geometry { automatic, gbuffer, visibility, compute };
AFTERGLOW_CHOICE(Geometry, "auto", "gbuffer", "visibility", "compute")

// Settings of the scene passes (G-buffer, lighting, geometry anti-aliasing).
struct RenderSettings {
    AntiAliasing aa = AntiAliasing::none;
    int msaaSamples = 4;   // 2, 4, 8
    int ssaaFactor = 2;    // render at k× width and height, filter down
    float ambient = 0.2f;  // the thesis's constant ambient (Blinn-Phong, and when IBL is off)
    int shadowMapSize = 2048;
    float shadowBias = 0.002f;
    int shadowPcf = 2;   // PCF kernel radius in texels: (2r+1)² taps
    int anisotropy = 0;  // material texture filtering: 0 = auto (16× on GPUs; off on CPU
                         // devices, where lavapipe's anisotropic sampling costs ~15×), 1..16
    // The scene and the HDR effects before TAA run at this fraction of the output size; TAA
    // (post.taa) reconstructs the output size from the jittered frames.
    float resolutionScale = 1.0f;
    IblSpecular iblSpecular = IblSpecular::ggx;
    int iblSamples = 64;  // ggx: GGX samples per texel of each prefiltered mip
    Geometry geometry = Geometry::automatic;
    // Planar reflection (render/planar_reflection.h): the scene drawn again mirrored in the plane
    // n·p = offset, from which SSR takes the reflection of every surface on that plane.
    bool planarReflection = false;
    glm::vec3 planarNormal{0.0f, 1.0f, 0.0f};
    float planarOffset = 0.0f;
    float planarScale = 1.0f;  // the mirrored image's size as a fraction of the scene's
    int planarSamples = 32;    // rays per pixel drawn from a rough surface's GGX lobe

    bool msaa() const { return aa == AntiAliasing::msaa && msaaSamples > 1; }
    bool ssaa() const { return aa == AntiAliasing::ssaa && ssaaFactor > 1; }

    template <class V>
    void visit(V& v) {
        v.choice("aa", aa);
        if (v.when(aa == AntiAliasing::msaa)) v.field("msaa_samples", msaaSamples, 1, 8);
        if (v.when(aa == AntiAliasing::ssaa)) v.field("ssaa_factor", ssaaFactor, 1, 4);
        v.field("ambient", ambient, 0.0f, 10.0f);
        v.field("shadow_map_size", shadowMapSize, 64, 8192);
        v.field("shadow_bias", shadowBias, 0.0f, 1.0f);
        v.field("shadow_pcf", shadowPcf, 0, 4);
        v.field("anisotropy", anisotropy, 0, 16);
        v.field("resolution_scale", resolutionScale, 0.5f, 1.0f);
        v.choice("ibl_specular", iblSpecular);
        if (v.when(iblSpecular == IblSpecular::ggx)) v.field("ibl_samples", iblSamples, 1, 4096);
        v.choice("geometry", geometry);
        v.field("planar_reflection", planarReflection);
        if (v.when(planarReflection)) {
            v.field("planar_normal", planarNormal);
            v.field("planar_offset", planarOffset, -1e6f, 1e6f);
            v.field("planar_scale", planarScale, 0.25f, 1.0f);
            v.field("planar_samples", planarSamples, 1, 256);
        }
    }
};

struct Scene {
    std::string name;
    std::filesystem::path file;  // empty for built-in scenes
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    std::vector<Animation> animations;  // what moves instances over time (asset/animation.h)
    std::vector<Light> lights;
    Environment environment;
    Camera camera;                     // the camera rendered: the first of `cameras` unless one is picked
    std::vector<NamedCamera> cameras;  // every camera of the file, in order (at least one)
    RenderSettings render;
    Json post = Json::object();  // the post chain's settings, read by post/

    int addTexture(Texture t);  // returns the index of an existing texture with the same key
    // The index of a texture with t's key, colour space and sampler (its image aside), or -1.
    int findTexture(const Texture& t) const;
    glm::vec3 boundsMin() const, boundsMax() const;
};

// Scene file (JSON) or built-in name. Overrides are "--set path=value" strings. `camera`
// (--camera): a camera's name or index in the file's list; empty = the first.
Scene loadScene(const std::string& fileOrBuiltin, const std::vector<std::string>& overrides = {}, const std::string& camera = {});
// Makes the camera of this name (or index: "0", "1" …) the scene's `camera`; an unknown one is an
// error naming the file and listing the names.
void selectCamera(Scene& s, const std::string& nameOrIndex);
Scene parseScene(const Json& doc, const std::filesystem::path& file);
// When `e` is about a value that a --set override wrote, throws it again as an error naming
// --set and the assignment (not the scene file); returns otherwise.
void rethrowAsOverride(const JsonError& e, const std::string& fileOrBuiltin, const std::vector<std::string>& overrides);
// The JSON document of a scene file or built-in scene, before parsing.
Json sceneDocument(const std::string& fileOrBuiltin);
Json demoSceneDocument();
// A model path in place of a scene (asset/model_scene.cpp): anything not ending in .json.
bool isModelPath(const std::string& fileOrBuiltin);
Json modelSceneDocument(const std::string& model);
void frameModel(Scene& s);  // camera in front of the scene's bounds
void warnIfUnlit(const Scene& s, const std::string& file);

// Models: appends meshes, materials and textures to `scene`, returns the mesh indices, with
// the node transforms of the file applied through the returned local transforms.
struct ImportedModel {
    std::vector<std::pair<int, glm::mat4>> parts;    // mesh index, transform within the model
    std::vector<int> partNodes;                      // each part's node in `tree`
    std::shared_ptr<const NodeTree> tree;            // the file's nodes (asset/animation.h)
    std::vector<std::shared_ptr<const Clip>> clips;  // the file's animations, in its order
    glm::vec3 boundsMin{0}, boundsMax{0};            // of the parts, in model space
};
// `node`: import only the node of that name and its children (empty = the whole file).
ImportedModel importModel(Scene& scene, const std::filesystem::path& path, const std::string& node = {});

// Procedural shapes (unit size, centred at the origin), with normals, tangents and UVs.
Mesh makeSphere(int segments, int rings);
Mesh makeBox();
Mesh makePlane();  // 1×1 in XZ, facing +Y

// Fills in tangents from positions, normals and UVs (per-triangle, averaged per vertex).
void computeTangents(Mesh& mesh);

}  // namespace afterglow
