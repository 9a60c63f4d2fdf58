// Scene files: JSON, strict (unknown fields and wrong types are errors naming the JSON path).
// Every field is documented in docs/scene-format.md.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "asset/scene.h"
#include "core/file.h"
#include "core/log.h"
#include "core/math.h"

namespace afterglow {

namespace fs = std::filesystem;

int Scene::findTexture(const Texture& t) const {
    for (size_t i = 0; i < textures.size(); ++i)
        if (textures[i].key == t.key && textures[i].srgb == t.srgb && textures[i].sampler == t.sampler) return int(i);
    return -1;
}

int Scene::addTexture(Texture t) {
    if (int i = findTexture(t); i >= 0) return i;
    textures.push_back(std::move(t));
    return int(textures.size() - 1);
}

float fovOfFocalLength(float focalLengthMm, float sensorHeightMm) {
    return glm::degrees(2.0f * std::atan(0.5f * sensorHeightMm / focalLengthMm));
}

float focalLengthOfFov(float fovDegrees, float sensorHeightMm) { return 0.5f * sensorHeightMm / std::tan(0.5f * glm::radians(fovDegrees)); }

float Lens::ev100() const { return std::log2(aperture * aperture / std::max(shutter, 1e-6f) * 100.0f / iso); }

glm::vec3 Scene::boundsMin() const {
    glm::vec3 lo(1e30f);
    for (const Instance& inst : instances)
        for (const Vertex& v : meshes[inst.mesh].vertices) lo = glm::min(lo, glm::vec3(inst.transform * glm::vec4(v.position, 1)));
    return instances.empty() ? glm::vec3(0) : lo;
}

glm::vec3 Scene::boundsMax() const {
    glm::vec3 hi(-1e30f);
    for (const Instance& inst : instances)
        for (const Vertex& v : meshes[inst.mesh].vertices) hi = glm::max(hi, glm::vec3(inst.transform * glm::vec4(v.position, 1)));
    return instances.empty() ? glm::vec3(0) : hi;
}

namespace {

const std::vector<std::string> kTopLevel = {"name", "models", "lights", "environment", "camera", "cameras", "render", "post"};

struct Parser {
    Scene& scene;
    fs::path file;
    fs::path dir;
    std::string fname() const { return file.empty() ? std::string("(built-in scene)") : file.string(); }

    int loadTexture(JsonObject& o, const char* key, bool srgb) {
        std::string p;
        if (!o.read(key, p)) return -1;
        fs::path path = resolvePath(dir, p);
        Texture t;
        t.key = path.string();
        t.srgb = srgb;
        if (int i = scene.findTexture(t); i >= 0) return i;  // before decoding the image again
        t.image = loadImage(path);
        return scene.addTexture(std::move(t));
    }

    // Reads material fields into `m`; only the fields present change.
    void readMaterial(JsonObject& o, Material& m) {
        std::string model;
        if (o.readChoice("model", model, {"blinn_phong", "metallic_roughness"}))
            m.model = model == "blinn_phong" ? ShadingModel::BlinnPhong : ShadingModel::MetallicRoughness;
        glm::vec3 c;
        if (o.read("base_color", c)) m.baseColor = glm::vec4(c, m.baseColor.a);
        float alpha;
        if (o.read("alpha", alpha, 0.0f, 1.0f)) m.baseColor.a = alpha;
        o.read("emissive", m.emissive);
        for (int i = 0; i < 3; ++i)
            if (m.emissive[i] < 0) o.fail("emissive", "must not be negative");
        float strength = 1.0f;
        if (o.read("emissive_strength", strength, 0.0f, 1e6f)) m.emissive *= strength;
        o.read("roughness", m.roughness, 0.0f, 1.0f);
        o.read("metallic", m.metallic, 0.0f, 1.0f);
        o.read("specular", m.specular, 0.0f, 10.0f);
        o.read("shininess", m.shininess, 1.0f, 10000.0f);
        o.read("reflectivity", m.reflectivity, 0.0f, 1.0f);
        o.read("alpha_mask", m.alphaMask);
        o.read("alpha_cutoff", m.alphaCutoff, 0.0f, 1.0f);
        o.read("double_sided", m.doubleSided);
        int t;
        if ((t = loadTexture(o, "base_color_texture", true)) >= 0) m.baseColorTex = t;
        if ((t = loadTexture(o, "normal_texture", false)) >= 0) m.normalTex = t;
        if ((t = loadTexture(o, "metallic_roughness_texture", false)) >= 0) m.metalRoughTex = t;
        if ((t = loadTexture(o, "occlusion_texture", false)) >= 0) m.occlusionTex = t;
        if ((t = loadTexture(o, "emissive_texture", true)) >= 0) m.emissiveTex = t;
        if ((t = loadTexture(o, "specular_texture", false)) >= 0) m.specularTex = t;
    }

    // A model file (and node selection) imported once, however many entries name it: each entry
    // is an instance of the same meshes (1000 entries of one file load in one import).
    struct Import {
        ImportedModel model;
        std::vector<Material> materials;  // as imported, before any entry's override
        int firstMaterial = 0;
        std::map<std::string, std::vector<std::pair<int, glm::mat4>>> variants;  // override JSON → parts
    };
    std::map<std::string, Import> imports;

    Import& import(const fs::path& file, const std::string& node) {
        std::string key = fs::absolute(file).lexically_normal().string() + '\n' + node;
        auto it = imports.find(key);
        if (it != imports.end()) return it->second;
        Import im;
        im.firstMaterial = int(scene.materials.size());
        im.model = importModel(scene, file, node);
        im.materials.assign(scene.materials.begin() + im.firstMaterial, scene.materials.end());
        return imports.emplace(key, std::move(im)).first->second;
    }

    // The parts of an imported model with this entry's material override applied. The first
    // entry (of each distinct override) gets the imported meshes; an entry with a different
    // override gets copies of them pointing at its own copies of the materials.
    std::vector<std::pair<int, glm::mat4>> partsWithMaterial(Import& im, JsonObject& o, const Json* mat) {
        std::string variant = mat ? mat->dump() : std::string();
        if (auto v = im.variants.find(variant); v != im.variants.end()) return v->second;
        bool first = im.variants.empty();
        int base = first ? im.firstMaterial : int(scene.materials.size());
        if (!first) scene.materials.insert(scene.materials.end(), im.materials.begin(), im.materials.end());
        for (size_t i = 0; mat && i < im.materials.size(); ++i) {
            JsonObject mo(*mat, o.pathOf("material"), fname());
            readMaterial(mo, scene.materials[size_t(base) + i]);
            mo.finish();
        }
        std::vector<std::pair<int, glm::mat4>> parts = im.model.parts;
        if (!first) {
            std::map<int, int> copies;  // imported mesh → its copy for this variant
            for (auto& [mesh, local] : parts) {
                auto [c, added] = copies.try_emplace(mesh, int(scene.meshes.size()));
                if (added) {
                    Mesh m = scene.meshes[size_t(mesh)];
                    m.material = base + (m.material - im.firstMaterial);
                    scene.meshes.push_back(std::move(m));
                }
                mesh = c->second;
            }
        }
        return im.variants.emplace(variant, std::move(parts)).first->second;
    }

    // "scale": one number for all axes or three; never zero.
    void readScale(JsonObject& o, glm::vec3& scale) {
        const Json* s = o.find("scale");
        if (!s) return;
        if (s->is_number()) scale = glm::vec3(toFloatInRange(s->get<double>(), [&](const std::string& why) { o.fail("scale", why); }));
        else o.read("scale", scale);
        if (scale.x == 0 || scale.y == 0 || scale.z == 0) o.fail("scale", "must be non-zero");
    }

    // The entry's placement: position, rotation (degrees about Y, then X, then Z) and scale.
    struct Placement {
        glm::vec3 position{0.0f}, rotation{0.0f}, scale{1.0f};
        glm::mat4 matrix() const { return modelMatrix(position, rotation, scale); }
    };
    Placement readPlacement(JsonObject& o) {
        Placement p;
        o.read("position", p.position);
        o.read("rotation", p.rotation);
        readScale(o, p.scale);
        return p;
    }

    // "animation": {"clip": name, "play": bool, "loop": bool, "keyframes": [{time, position,
    // rotation, scale}, …]}. `im` is the entry's imported file (null for a shape). Returns
    // whether anything moves: the file's clip or the keyframes.
    bool readAnimation(JsonObject& o, const ImportedModel* im, Animation& a) {
        const Json* j = o.find("animation");
        bool play = im && !im->clips.empty();
        if (!j) {
            if (play) a.clip = im->clips.front();
            return play;
        }
        JsonObject ao(*j, o.pathOf("animation"), fname());
        std::string clip;
        ao.read("play", play);
        ao.read("loop", a.loop);
        if (ao.read("clip", clip)) {
            if (!im) ao.fail("clip", "a shape has no clips");
            auto it = std::find_if(im->clips.begin(), im->clips.end(), [&](const auto& c) { return c->name == clip; });
            std::vector<std::string> names;
            for (const auto& c : im->clips) names.push_back("'" + c->name + "'");
            if (it == im->clips.end())
                ao.fail("clip", fmt::format("no clip named '{}' in the file; it has {}", clip,
                                            names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
            a.clip = play ? *it : nullptr;
        } else if (play && im && !im->clips.empty()) {
            a.clip = im->clips.front();
        }
        if (const Json* keys = ao.find("keyframes")) readKeyframes(ao, *keys, a.keyframes);
        ao.finish();
        return a.clip || !a.keyframes.empty();
    }

    void readKeyframes(JsonObject& ao, const Json& keys, Track& track) {
        if (!keys.is_array() || keys.empty()) ao.fail("keyframes", "expected a non-empty array");
        float last = -1.0f;
        for (size_t i = 0; i < keys.size(); ++i) {
            JsonObject k(keys[i], ao.pathOf(fmt::format("keyframes[{}]", i)), fname());
            float t = 0.0f;
            if (!k.read("time", t, 0.0f, 1e6f)) k.fail("time", "required");
            if (t <= last) k.fail("time", fmt::format("keyframe times must increase ({} after {})", t, last));
            last = t;
            glm::vec3 v;
            if (k.read("position", v)) track.position.push_back({t, v});
            if (k.read("rotation", v)) track.rotation.push_back({t, glm::quat_cast(glm::mat3(modelMatrix({}, v, glm::vec3(1.0f))))});
            if (k.find("scale")) {
                glm::vec3 sc(1.0f);
                readScale(k, sc);
                track.scale.push_back({t, sc});
            }
            k.finish();
        }
    }

    void readModel(const Json& j, const std::string& path) {
        JsonObject o(j, path, fname());
        std::string modelPath, shape;
        bool hasPath = o.read("path", modelPath);
        bool hasShape = o.readChoice("shape", shape, {"sphere", "box", "plane"});
        if (hasPath == hasShape) o.fail("path", "a model needs exactly one of \"path\" or \"shape\"");
        Placement place = readPlacement(o);
        const size_t firstInstance = scene.instances.size();
        Animation anim;
        anim.placement = place.matrix();
        if (hasShape) {
            addShape(o, path, shape, anim.placement);
            anim.parts = {{firstInstance, -1}};
            if (readAnimation(o, nullptr, anim)) scene.animations.push_back(std::move(anim));
        } else {
            std::string node, origin = "file";
            o.read("node", node);
            o.readChoice("origin", origin, {"file", "bottom_center"});
            Import& im = import(resolvePath(dir, modelPath), node);
            if (origin == "bottom_center") {
                // Move the model so the centre of its bounds' bottom face sits at its position.
                glm::vec3 c = (im.model.boundsMin + im.model.boundsMax) * 0.5f;
                anim.pivot = glm::translate(glm::mat4(1.0f), -glm::vec3(c.x, im.model.boundsMin.y, c.z));
            }
            const glm::mat4 world = anim.placement * anim.pivot;
            for (auto& [mesh, local] : partsWithMaterial(im, o, o.find("material"))) scene.instances.push_back({mesh, world * local});
            anim.tree = im.model.tree;
            for (size_t k = 0; k < im.model.partNodes.size(); ++k) anim.parts.push_back({firstInstance + k, im.model.partNodes[k]});
            if (readAnimation(o, &im.model, anim)) scene.animations.push_back(std::move(anim));
        }
        o.finish();
    }

    void addShape(JsonObject& o, const std::string& path, const std::string& shape, const glm::mat4& world) {
        int segments = 64;
        o.read("segments", segments, 3, 1024);
        Mesh mesh = shape == "sphere" ? makeSphere(segments, segments / 2) : shape == "box" ? makeBox() : makePlane();
        Material m;
        if (const Json* mat = o.find("material")) {
            JsonObject mo(*mat, o.pathOf("material"), fname());
            readMaterial(mo, m);
            mo.finish();
        }
        m.name = fmt::format("{}#{}", path, shape);
        scene.materials.push_back(m);
        mesh.material = int(scene.materials.size() - 1);
        mesh.name = shape;
        scene.meshes.push_back(std::move(mesh));
        scene.instances.push_back({int(scene.meshes.size() - 1), world});
    }

    void readRender(const Json& j) {
        // render.exposure was read by no shader (tone mapping has its own exposure); older scenes
        // that set it still load.
        if (j.is_object() && j.contains("exposure")) {
            log::problem(fname() + ": render.exposure", "no longer used (post.tonemap.exposure sets the exposure); ignored");
            Json rest = j;
            rest.erase("exposure");
            readSettings(rest, "render", fname(), scene.render);
        } else {
            readSettings(j, "render", fname(), scene.render);
        }
    }

    void readLight(const Json& j, const std::string& path) {
        JsonObject o(j, path, fname());
        Light l;
        std::string type = "point";
        o.readChoice("type", type, {"directional", "point", "spot"});
        l.type = type == "directional" ? Light::Type::Directional : type == "spot" ? Light::Type::Spot : Light::Type::Point;
        o.read("position", l.position);
        if (o.read("direction", l.direction)) {
            if (glm::length(l.direction) < 1e-6f) o.fail("direction", "must not be zero");
            l.direction = glm::normalize(l.direction);
        }
        o.read("color", l.color);
        o.read("intensity", l.intensity, 0.0f, 1e9f);
        o.read("range", l.range, 0.0f, 1e9f);
        std::string falloff = "inverse_square";
        o.readChoice("falloff", falloff, {"inverse_square", "none"});
        l.inverseSquare = falloff == "inverse_square";
        o.read("inner_angle", l.innerAngle, 0.0f, 90.0f);
        o.read("outer_angle", l.outerAngle, 0.0f, 90.0f);
        if (l.outerAngle < l.innerAngle) o.fail("outer_angle", "must not be smaller than inner_angle");
        o.read("shadow", l.shadow);
        if (l.shadow && l.type != Light::Type::Directional) o.fail("shadow", "shadow maps are supported for directional lights only");
        o.finish();
        scene.lights.push_back(l);
    }

    void readEnvironment(const Json& j) {
        JsonObject o(j, "environment", fname());
        Environment& e = scene.environment;
        std::string p;
        if (o.read("path", p)) e.path = resolvePath(dir, p).string();
        o.read("color", e.color);
        o.read("intensity", e.intensity, 0.0f, 1e6f);
        o.read("rotation", e.rotation, -360.0f, 360.0f);
        o.read("background", e.background);
        o.read("ibl", e.ibl);
        o.finish();
        if (!e.path.empty()) {
            e.image = loadImage(e.path);
            if (e.image.type != Image::Type::F32) {
                // An 8-bit sky is sRGB-encoded: decode to linear floats.
                Image f;
                f.width = e.image.width;
                f.height = e.image.height;
                f.type = Image::Type::F32;
                f.f32.resize(e.image.u8.size());
                for (size_t i = 0; i < f.f32.size(); ++i) {
                    float c = e.image.u8[i] / 255.0f;
                    f.f32[i] = (i % 4 == 3) ? c : (c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f));
                }
                e.image = std::move(f);
            }
        }
    }

    // A camera block at `path` ("camera", "cameras[1]"); `name` is its "name" field when given.
    NamedCamera readCamera(const Json& j, const std::string& path, const std::string& defaultName) {
        JsonObject o(j, path, fname());
        NamedCamera named{defaultName, {}};
        if (o.read("name", named.name) && named.name.empty()) o.fail("name", "must not be empty");
        Camera& c = named.camera;
        o.read("position", c.position);
        bool hasTarget = o.read("target", c.target);
        float yaw = 0, pitch = 0;
        bool hasYaw = o.read("yaw", yaw, -3600.0f, 3600.0f);
        bool hasPitch = o.read("pitch", pitch, -89.0f, 89.0f);
        if (hasTarget && (hasYaw || hasPitch)) o.fail("target", "give either target or yaw/pitch, not both");
        if (hasYaw || hasPitch) c.target = c.position + directionFromYawPitch(yaw, pitch);
        bool hasFov = o.read("fov", c.fov, 1.0f, 179.0f);
        o.read("near", c.zNear, 1e-5f, 1e6f);
        o.read("far", c.zFar, 1e-4f, 1e9f);
        if (c.zFar <= c.zNear) o.fail("far", "must be greater than near");
        if (glm::length(c.target - c.position) < 1e-6f) o.fail("target", "must differ from position");
        readLens(o, c, hasFov);
        // Yaw and pitch name no distance to focus at (with a target, completeLens focuses there).
        if ((hasYaw || hasPitch) && !o.find("focus_distance")) c.lens.focusDistance = 10.0f;
        o.finish();
        completeLens(c);
        return named;
    }

    // "camera" (first) and then each of "cameras"; names are unique, so --camera finds one.
    void readCameras(JsonObject& root) {
        std::vector<NamedCamera>& all = scene.cameras;
        if (const Json* cam = root.find("camera")) all.push_back(readCamera(*cam, "camera", "cam0"));
        if (const Json* list = root.find("cameras")) {
            if (!list->is_array() || list->empty()) root.fail("cameras", "expected a non-empty array of cameras");
            for (size_t i = 0; i < list->size(); ++i) {
                std::string path = fmt::format("cameras[{}]", i);
                NamedCamera c = readCamera((*list)[i], path, fmt::format("cam{}", all.size()));
                for (const NamedCamera& earlier : all)
                    if (earlier.name == c.name) throw JsonError(fname(), path + ".name", fmt::format("a second camera named '{}'", c.name));
                all.push_back(std::move(c));
            }
        }
        if (all.empty()) {
            all.push_back({"cam0", {}});
            completeLens(all.back().camera);
        }
        scene.camera = all.front().camera;
    }

    // The physical fields: a focal length (with the sensor) in place of the FOV, the aperture,
    // focus, shutter and ISO. Each must be positive (the shutter may be 0: no motion blur).
    static void readLens(JsonObject& o, Camera& c, bool hasFov) {
        Lens& l = c.lens;
        auto positive = [&](const char* key, float& v, float hi, const char* what) {
            if (o.read(key, v, -1e30f, 1e30f) && !(v > 0.0f)) o.fail(key, fmt::format("{} must be > 0", what));
            if (v > hi) o.fail(key, fmt::format("{} is out of range (at most {})", what, hi));
        };
        positive("sensor", l.sensorHeight, 1000.0f, "the sensor's height (mm)");
        bool hasFocal = o.find("focal_length") != nullptr;
        positive("focal_length", l.focalLength, 1e5f, "the focal length (mm)");
        if (hasFocal && hasFov) o.fail("focal_length", "give either fov or focal_length, not both");
        if (hasFocal) c.fov = fovOfFocalLength(l.focalLength, l.sensorHeight);
        if (hasFocal && (c.fov < 1.0f || c.fov > 179.0f))
            o.fail("focal_length",
                   fmt::format("{} mm on a {} mm sensor is a FOV of {:.3g}° (1..179)", l.focalLength, l.sensorHeight, c.fov));
        positive("aperture", l.aperture, 1e4f, "the f-number");
        positive("focus_distance", l.focusDistance, 1e9f, "the focus distance (m)");
        if (o.read("shutter", l.shutter, -1e30f, 1e30f) && !(l.shutter >= 0.0f)) o.fail("shutter", "the shutter time (s) must be >= 0");
        if (l.shutter > 60.0f) o.fail("shutter", "the shutter time is out of range (at most 60 s)");
        positive("iso", l.iso, 1e7f, "the ISO sensitivity");
    }

    // What the scene file left to the FOV and the pose: the focal length, and the focus at the
    // target (what the camera looks at).
    static void completeLens(Camera& c) {
        if (c.lens.focalLength <= 0.0f) c.lens.focalLength = focalLengthOfFov(c.fov, c.lens.sensorHeight);
        if (c.lens.focusDistance <= 0.0f) c.lens.focusDistance = glm::length(c.target - c.position);
    }

    void parse(const Json& doc) {
        JsonObject root(doc, "", fname());
        root.read("name", scene.name);
        if (const Json* models = root.find("models")) {
            if (!models->is_array()) root.fail("models", "expected an array");
            if (models->size() > limits().maxModels)
                root.fail("models", fmt::format("more than the limit of {} models", limits().maxModels));
            for (size_t i = 0; i < models->size(); ++i) readModel((*models)[i], fmt::format("models[{}]", i));
        }
        if (const Json* lights = root.find("lights")) {
            if (!lights->is_array()) root.fail("lights", "expected an array");
            if (lights->size() > limits().maxLights)
                root.fail("lights", fmt::format("more than the limit of {} lights", limits().maxLights));
            for (size_t i = 0; i < lights->size(); ++i) readLight((*lights)[i], fmt::format("lights[{}]", i));
        }
        if (const Json* env = root.find("environment")) readEnvironment(*env);
        readCameras(root);
        if (const Json* r = root.find("render")) readRender(*r);
        if (const Json* p = root.find("post")) {
            if (!p->is_object()) root.fail("post", "expected an object");
            scene.post = *p;  // validated by the post chain, which owns those settings
        }
        root.finish();
        size_t vertices = 0;
        for (const Mesh& m : scene.meshes) vertices += m.vertices.size();
        size_t indices = 0;
        for (const Mesh& m : scene.meshes) indices += m.indices.size();
        const Limits& lim = limits();
        if (vertices > lim.maxVertices)
            throw Error(fname(), fmt::format("scene has {} vertices, more than the limit of {}", vertices, lim.maxVertices));
        if (indices > lim.maxIndices)
            throw Error(fname(), fmt::format("scene has {} indices, more than the limit of {}", indices, lim.maxIndices));
        if (scene.instances.size() > lim.maxInstances)
            throw Error(fname(),
                        fmt::format("scene has {} model instances, more than the limit of {}", scene.instances.size(), lim.maxInstances));
        if (scene.materials.empty()) scene.materials.push_back(Material{});
    }
};

}  // namespace

Scene parseScene(const Json& doc, const fs::path& file) {
    Scene scene;
    scene.file = file;
    Parser p{scene, file, file.empty() ? fs::path() : file.parent_path()};
    p.parse(doc);
    if (scene.name.empty()) scene.name = file.empty() ? "scene" : file.stem().string();
    animateScene(scene, 0.0f);  // a scene loads as it is at time 0
    return scene;
}

Json sceneDocument(const std::string& fileOrBuiltin) {
    if (fileOrBuiltin == "demo") return demoSceneDocument();
    if (isModelPath(fileOrBuiltin)) return modelSceneDocument(fileOrBuiltin);
    std::string text = readTextFile(fileOrBuiltin);
    try {
        return Json::parse(text);
    } catch (const Json::parse_error& e) {
        throw Error(fileOrBuiltin, fmt::format("malformed JSON at byte {}", e.byte));
    } catch (const Json::out_of_range& e) {
        // nlohmann's "number overflow parsing '1e999'", without its "[json.exception…]" prefix
        std::string what = e.what();
        throw Error(fileOrBuiltin, fmt::format("malformed JSON: {}", what.substr(what.find(']') + 2)));
    } catch (const Json::exception& e) { throw Error(fileOrBuiltin, fmt::format("malformed JSON: {}", e.what())); }
}

void rethrowAsOverride(const JsonError& e, const std::string& fileOrBuiltin, const std::vector<std::string>& overrides) {
    std::string fname = fileOrBuiltin == "demo" ? "(built-in scene)" : fileOrBuiltin;
    if (e.where() != fname || e.jsonPath().empty()) return;
    std::string assignment = overrideAt(e.jsonPath(), overrides, "post", kTopLevel);
    if (!assignment.empty()) throw Error("--set", fmt::format("'{}': {}: {}", assignment, e.jsonPath(), e.reason()));
}

void selectCamera(Scene& s, const std::string& nameOrIndex) {
    if (nameOrIndex.empty()) return;
    std::vector<std::string> names;
    for (const NamedCamera& c : s.cameras) names.push_back(c.name);
    for (const NamedCamera& c : s.cameras)
        if (c.name == nameOrIndex) {
            s.camera = c.camera;
            return;
        }
    const std::string file = s.file.empty() ? s.name : s.file.string();
    const bool digits = nameOrIndex.find_first_not_of("0123456789") == std::string::npos;
    if (digits && nameOrIndex.size() < 9 && std::stoul(nameOrIndex) < s.cameras.size()) {
        s.camera = s.cameras[std::stoul(nameOrIndex)].camera;
        return;
    }
    if (digits)
        throw Error(file, fmt::format("--camera {}: out of range, the scene has {} camera(s): 0..{} ({})", nameOrIndex, names.size(),
                                      names.size() - 1, fmt::join(names, ", ")));
    throw Error(file, fmt::format("--camera {}: no camera of that name (cameras: {})", nameOrIndex, fmt::join(names, ", ")));
}

Scene loadScene(const std::string& fileOrBuiltin, const std::vector<std::string>& overrides, const std::string& camera) {
    Json doc = sceneDocument(fileOrBuiltin);
    for (const std::string& o : overrides) applyOverride(doc, o, "post", kTopLevel);
    bool builtin = fileOrBuiltin == "demo";
    Scene s;
    try {
        s = parseScene(doc, builtin ? fs::path() : fs::path(fileOrBuiltin));
    } catch (const JsonError& e) {
        rethrowAsOverride(e, fileOrBuiltin, overrides);
        throw;
    }
    if (builtin) s.name = fileOrBuiltin;
    bool cameraSet = std::any_of(overrides.begin(), overrides.end(), [](const std::string& o) { return o.rfind("camera.", 0) == 0; });
    selectCamera(s, camera);
    if (isModelPath(fileOrBuiltin) && !cameraSet) frameModel(s);
    if (s.cameras.size() == 1) s.cameras.front().camera = s.camera;  // a framed model's camera is its one camera
    warnIfUnlit(s, fileOrBuiltin);
    return s;
}

}  // namespace afterglow
