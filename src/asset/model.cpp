// Model import through assimp: OBJ/MTL, glTF 2.0 (.gltf/.glb), DAE, PLY and the rest assimp
// reads. Meshes stay indexed; normals and tangents are generated when missing; node transforms
// are honoured.
#include <assimp/DefaultIOSystem.h>
#include <assimp/GltfMaterial.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <minizip/unzip.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>

#include "asset/assimp_import.h"
#include "asset/model_animation.h"
#include "asset/scene.h"
#include "asset/texture_lookup.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"

namespace afterglow {

namespace fs = std::filesystem;

namespace {

glm::mat4 toGlm(const aiMatrix4x4& m) {
    // assimp is row-major, glm column-major
    return glm::transpose(glm::mat4(m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4));
}

// A bump map holds heights; a normal map holds mostly-blue vectors. OBJ exporters put either in
// map_bump, so look at the pixels: heights become normals by central differences.
bool looksLikeNormalMap(const Image& img) {
    if (img.type != Image::Type::U8) return false;
    double r = 0, g = 0, b = 0;
    size_t n = size_t(img.width) * img.height;
    for (size_t i = 0; i < n; ++i) {
        r += img.u8[i * 4];
        g += img.u8[i * 4 + 1];
        b += img.u8[i * 4 + 2];
    }
    r /= 255.0 * n;
    g /= 255.0 * n;
    b /= 255.0 * n;
    return b > 0.7 && std::abs(r - 0.5) < 0.15 && std::abs(g - 0.5) < 0.15;
}

// glTF 2.0 sampler filters (the spec's "Samplers" section: 9728 NEAREST, 9729 LINEAR, 9984..9987
// NEAREST/LINEAR_MIPMAP_NEAREST/LINEAR) and assimp's wrap modes, as the renderer's sampler.
TextureSampler samplerOf(const aiMaterial* m, aiTextureType type, const aiTextureMapMode modes[2]) {
    auto wrap = [](aiTextureMapMode mode) {
        return mode == aiTextureMapMode_Mirror                                    ? TextureSampler::Wrap::MirroredRepeat
               : mode == aiTextureMapMode_Clamp || mode == aiTextureMapMode_Decal ? TextureSampler::Wrap::Clamp
                                                                                  : TextureSampler::Wrap::Repeat;
    };
    TextureSampler s;
    s.wrapU = wrap(modes[0]);
    s.wrapV = wrap(modes[1]);
    int f = 0;
    if (m->Get(AI_MATKEY_GLTF_MAPPINGFILTER_MAG(type, 0), f) == AI_SUCCESS) s.nearestMag = f == 9728;
    if (m->Get(AI_MATKEY_GLTF_MAPPINGFILTER_MIN(type, 0), f) == AI_SUCCESS) {
        s.nearestMin = f == 9728 || f == 9984 || f == 9986;
        s.mip = f == 9728 || f == 9729   ? TextureSampler::Mip::None
                : f == 9984 || f == 9985 ? TextureSampler::Mip::Nearest
                                         : TextureSampler::Mip::Linear;
    }
    return s;
}

Image heightToNormal(const Image& h, float strength = 4.0f) {
    Image n = h;
    auto height = [&](int x, int y) {
        x = (x + h.width) % h.width;
        y = (y + h.height) % h.height;
        return h.u8[(size_t(y) * h.width + x) * 4] / 255.0f;
    };
    for (int y = 0; y < h.height; ++y)
        for (int x = 0; x < h.width; ++x) {
            float dx = (height(x + 1, y) - height(x - 1, y)) * strength;
            float dy = (height(x, y + 1) - height(x, y - 1)) * strength;
            glm::vec3 v = glm::normalize(glm::vec3(-dx, -dy, 1.0f)) * 0.5f + 0.5f;
            uint8_t* o = &n.u8[(size_t(y) * h.width + x) * 4];
            o[0] = uint8_t(v.x * 255 + 0.5f);
            o[1] = uint8_t(v.y * 255 + 0.5f);
            o[2] = uint8_t(v.z * 255 + 0.5f);
            o[3] = 255;
        }
    return n;
}

// assimp 5.2 opens the files a glTF refers to (its .bin buffers) by the URI as written, though
// glTF URIs are percent-encoded (glTF 2.0 spec, "URIs"): "my%20mesh.bin" is "my mesh.bin". Files
// that are not found as named are tried decoded.
class PercentDecodingIO : public Assimp::DefaultIOSystem {
public:
    bool Exists(const char* file) const override {
        return DefaultIOSystem::Exists(file) || DefaultIOSystem::Exists(percentDecode(file).c_str());
    }
    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (DefaultIOSystem::Exists(file)) return DefaultIOSystem::Open(file, mode);
        return DefaultIOSystem::Open(percentDecode(file).c_str(), mode);
    }
};

struct Importer {
    Scene& scene;
    fs::path path;
    std::string nodeName;
    bool nodeFound = false;
    const aiScene* ai = nullptr;
    std::vector<int> meshIndex;  // assimp mesh → scene mesh (-1 if skipped)

    // An 8-bit image from assimp's embedded texture: compressed file bytes (mHeight 0) or texels.
    Image embeddedImage(const aiTexture* emb, const std::string& name) {
        if (emb->mHeight == 0) return loadImageFromMemory({reinterpret_cast<const uint8_t*>(emb->pcData), emb->mWidth}, name);
        Image img;
        img.width = int(emb->mWidth);
        img.height = int(emb->mHeight);
        img.u8.resize(size_t(emb->mWidth) * emb->mHeight * 4);
        for (size_t i = 0; i < size_t(emb->mWidth) * emb->mHeight; ++i) {
            const aiTexel& x = emb->pcData[i];
            img.u8[i * 4] = x.r;
            img.u8[i * 4 + 1] = x.g;
            img.u8[i * 4 + 2] = x.b;
            img.u8[i * 4 + 3] = x.a;
        }
        return img;
    }

    // The file a texture reference names (texture_lookup.h), with a warning when it was found
    // by its name rather than where the path says; nullopt, and a warning (an error with
    // --strict), when it is nowhere: the material then renders without it.
    std::optional<fs::path> textureFile(const std::string& ref, bool gltf) {
        TextureLookup found = locateTexture(path.parent_path(), ref, gltf);
        if (found.file.empty()) {
            log::problem(path.string(), fmt::format("texture '{}' not found (also looked for '{}' next to the model and in "
                                                    "textures/); the material renders without it",
                                                    ref, found.name));
            return std::nullopt;
        }
        if (found.byName) log::warn("{}: texture '{}' not found where the path says; using {}", path.string(), ref, found.file.string());
        return found.file;
    }

    // A texture inside a .zae (a zip archive of the .dae and its images; COLLADA 1.5, "ZAE"),
    // named relative to the archive's root as the .dae inside refers to it.
    std::optional<std::vector<uint8_t>> archiveTexture(const std::string& ref) {
        std::string ext = path.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext != ".zae") return std::nullopt;
        std::string name = normaliseReference(ref, false);
        while (name.rfind("./", 0) == 0) name = name.substr(2);
        // minizip, the library assimp's own ZAE reader uses; 2 = match the name in any case.
        std::unique_ptr<void, int (*)(unzFile)> zip(unzOpen64(path.c_str()), unzClose);
        if (!zip || unzLocateFile(zip.get(), name.c_str(), 2) != UNZ_OK) return std::nullopt;
        unz_file_info64 info;
        if (unzGetCurrentFileInfo64(zip.get(), &info, nullptr, 0, nullptr, 0, nullptr, 0) != UNZ_OK) return std::nullopt;
        if (info.uncompressed_size > limits().maxFileBytes)
            throw Error(path.string(), fmt::format("texture '{}' in the archive is larger than the file size limit", name));
        std::vector<uint8_t> bytes(size_t(info.uncompressed_size));
        bool ok = unzOpenCurrentFile(zip.get()) == UNZ_OK;
        ok = ok && (bytes.empty() || unzReadCurrentFile(zip.get(), bytes.data(), unsigned(bytes.size())) == int(bytes.size()));
        ok = unzCloseCurrentFile(zip.get()) == UNZ_OK && ok;  // checks the CRC
        if (!ok) throw Error(path.string(), fmt::format("cannot read texture '{}' from the archive", name));
        return bytes;
    }

    // Where the image a texture reference names comes from: embedded in the file, inside the
    // .zae archive, or a file found by textureFile. nullopt when it is nowhere.
    struct Source {
        std::string key;  // shares textures between materials
        std::function<Image()> load;
    };
    std::optional<Source> textureSource(const std::string& s, bool gltf) {
        std::string inModel = fmt::format("{}#{}", path.string(), s);
        if (const aiTexture* emb = ai->GetEmbeddedTexture(s.c_str()))
            return Source{inModel, [this, emb, inModel] { return embeddedImage(emb, inModel); }};
        if (std::optional<std::vector<uint8_t>> bytes = archiveTexture(s))
            return Source{inModel, [b = std::move(*bytes), inModel] { return loadImageFromMemory(b, inModel); }};
        std::optional<fs::path> file = textureFile(s, gltf);
        if (!file) return std::nullopt;
        return Source{file->lexically_normal().string(), [f = *file] { return loadImage(f); }};
    }

    int texture(const aiMaterial* m, aiTextureType type, bool srgb, bool gltf, bool asNormal = false) {
        aiString p;
        aiTextureMapMode modes[3] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap, aiTextureMapMode_Wrap};
        if (m->GetTexture(type, 0, &p, nullptr, nullptr, nullptr, nullptr, modes) != AI_SUCCESS) return -1;
        std::optional<Source> src = textureSource(p.C_Str(), gltf);
        if (!src) return -1;
        Texture t;
        t.key = src->key;
        t.srgb = srgb;
        t.sampler = samplerOf(m, type, modes);
        if (int i = scene.findTexture(t); i >= 0) return i;  // before decoding the image again
        try {                                                // errors name the model, then the texture
            t.image = src->load();
        } catch (const Error& e) { throw Error(path.string(), fmt::format("texture {}", e.what())); }
        if (t.image.type != Image::Type::U8)
            throw Error(path.string(), fmt::format("texture {}: HDR images are not supported as material textures", t.key));
        if (asNormal && !looksLikeNormalMap(t.image)) t.image = heightToNormal(t.image);
        return scene.addTexture(std::move(t));
    }

    Material material(const aiMaterial* m, bool gltf) {
        Material out;
        aiString name;
        if (m->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
        aiColor4D c;
        float f;
        if (gltf) {
            out.model = ShadingModel::MetallicRoughness;
            if (m->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS) out.baseColor = {c.r, c.g, c.b, c.a};
            else if (m->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) out.baseColor = {c.r, c.g, c.b, c.a};
            if (m->Get(AI_MATKEY_METALLIC_FACTOR, f) == AI_SUCCESS) out.metallic = f;
            if (m->Get(AI_MATKEY_ROUGHNESS_FACTOR, f) == AI_SUCCESS) out.roughness = f;
            out.baseColorTex = texture(m, aiTextureType_BASE_COLOR, true, gltf);
            if (out.baseColorTex < 0) out.baseColorTex = texture(m, aiTextureType_DIFFUSE, true, gltf);
            out.metalRoughTex = texture(m, aiTextureType_UNKNOWN, false, gltf);  // glTF metallicRoughness
            out.occlusionTex = texture(m, aiTextureType_LIGHTMAP, false, gltf);
            aiString mode;
            if (m->Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS && std::string(mode.C_Str()) == "MASK") {
                out.alphaMask = true;
                m->Get(AI_MATKEY_GLTF_ALPHACUTOFF, out.alphaCutoff);
            }
        } else {
            out.model = ShadingModel::BlinnPhong;
            if (m->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) out.baseColor = {c.r, c.g, c.b, 1.0f};
            if (m->Get(AI_MATKEY_OPACITY, f) == AI_SUCCESS) out.baseColor.a = f;
            if (m->Get(AI_MATKEY_COLOR_SPECULAR, c) == AI_SUCCESS) out.specular = 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
            if (m->Get(AI_MATKEY_SHININESS, f) == AI_SUCCESS && f >= 1.0f) out.shininess = f;
            out.baseColorTex = texture(m, aiTextureType_DIFFUSE, true, gltf);
            out.specularTex = texture(m, aiTextureType_SPECULAR, false, gltf);
        }
        out.normalTex = texture(m, aiTextureType_NORMALS, false, gltf, false);
        if (out.normalTex < 0) out.normalTex = texture(m, aiTextureType_HEIGHT, false, gltf, true);
        if (m->Get(AI_MATKEY_COLOR_EMISSIVE, c) == AI_SUCCESS) out.emissive = {c.r, c.g, c.b};
        if (m->Get(AI_MATKEY_EMISSIVE_INTENSITY, f) == AI_SUCCESS) out.emissive *= f;
        out.emissiveTex = texture(m, aiTextureType_EMISSIVE, true, gltf);
        if (out.emissiveTex >= 0 && out.emissive == glm::vec3(0)) out.emissive = glm::vec3(1);
        int twoSided = 0;
        if (m->Get(AI_MATKEY_TWOSIDED, twoSided) == AI_SUCCESS) out.doubleSided = twoSided != 0;
        return out;
    }

    // Walks the hierarchy: every node goes into `tree` (animations move them), each selected
    // node's meshes become parts with the node's rest transform.
    void nodes(const aiNode* n, int parent, const glm::mat4& parentGlobal, ImportedModel& out, NodeTree& tree, int depth, bool selected) {
        if (depth > 256) throw Error(path.string(), "node hierarchy deeper than 256 levels");
        const int index = int(tree.nodes.size());
        tree.nodes.push_back({n->mName.C_Str(), parent, toGlm(n->mTransformation)});
        glm::mat4 m = parentGlobal * tree.nodes.back().local;
        if (!selected && !nodeFound && nodeName == n->mName.C_Str()) selected = nodeFound = true;  // first match only
        if (selected)
            for (unsigned i = 0; i < n->mNumMeshes; ++i)
                if (n->mMeshes[i] < meshIndex.size() && meshIndex[n->mMeshes[i]] >= 0) {
                    out.parts.push_back({meshIndex[n->mMeshes[i]], m});
                    out.partNodes.push_back(index);
                }
        if (out.parts.size() > limits().maxInstances || tree.nodes.size() > limits().maxInstances)
            throw Error(path.string(), fmt::format("more than the limit of {} mesh instances or nodes", limits().maxInstances));
        for (unsigned i = 0; i < n->mNumChildren; ++i) nodes(n->mChildren[i], index, m, out, tree, depth + 1, selected);
    }

    // assimp 5.2's PLY reader never returns on two kinds of header (both found by fuzzing): one
    // without "end_header", and one whose "end_header" is not a line of its own (the PLY format
    // ends the header with "end_header" and a line break). Check before handing it the file.
    void rejectKnownHangs(std::ifstream& in) {
        std::string head(4096, '\0');
        in.read(head.data(), std::streamsize(head.size()));
        head.resize(size_t(in.gcount()));
        // assimp takes "ply" in any case as the magic word
        if (head.size() < 3 || std::tolower(head[0]) != 'p' || std::tolower(head[1]) != 'l' || std::tolower(head[2]) != 'y') return;
        size_t end = head.find("end_header");
        if (end == std::string::npos) throw Error(path.string(), "cannot import model: PLY header without end_header in its first 4 KiB");
        size_t after = head.find_first_not_of(" \t\r", end + 10);
        if (head[end - 1] != '\n' || after == std::string::npos || head[after] != '\n')
            throw Error(path.string(), "cannot import model: PLY end_header is not a line of its own");
    }

    // assimp answers a GLB cut short with "No suitable reader found". The GLB header (glTF 2.0
    // spec, "Binary glTF Layout": magic "glTF", version, total length, then chunks of length +
    // type) says how long the file must be: say it is truncated.
    void rejectTruncatedGlb(std::ifstream& in) {
        in.clear();
        in.seekg(0, std::ios::end);
        uint64_t size = uint64_t(in.tellg());
        in.seekg(0);
        uint32_t h[5] = {};
        in.read(reinterpret_cast<char*>(h), sizeof h);
        uint64_t got = uint64_t(in.gcount());
        bool glb = got >= 4 && std::memcmp(h, "glTF", 4) == 0;
        if (!glb) {
            std::string ext = path.extension().string();
            if (ext != ".glb" && ext != ".GLB") return;
            throw Error(path.string(),
                        size < 12 ? "truncated GLB: shorter than its 12-byte header" : "not a GLB file: it does not start with \"glTF\"");
        }
        if (got < 12) throw Error(path.string(), "truncated GLB: shorter than its 12-byte header");
        if (h[2] > size) throw Error(path.string(), fmt::format("truncated GLB: the header says {} bytes, the file has {}", h[2], size));
        if (got < 20 || 20 + uint64_t(h[3]) > size)
            throw Error(path.string(), fmt::format("truncated GLB: its JSON chunk runs past the end of the file ({} bytes)", size));
    }

    Assimp::Importer reader;  // owns `ai`, read back from the child process that imported the file

    void importFile() {
        {
            std::ifstream in = openForRead(path);  // exists, a regular file, within the size limit
            rejectKnownHangs(in);
            rejectTruncatedGlb(in);
        }
        ai = importInChildProcess(reader, path,
                                  aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                                      aiProcess_CalcTangentSpace | aiProcess_SortByPType | aiProcess_ValidateDataStructure |
                                      aiProcess_FlipUVs | aiProcess_FindInvalidData,
                                  [](Assimp::Importer& imp) {
                                      // Lines and points are dropped; what remains is triangulated.
                                      imp.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
                                      imp.SetIOHandler(new PercentDecodingIO);  // the importer owns it
                                  });
        if (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw Error(path.string(), "model file is incomplete");
    }

    // One triangle mesh as ours: finite positions, unit normals, indices in range, our tangents.
    Mesh convertMesh(const aiMesh* am, int materialBase) const {
        Mesh mesh;
        mesh.name = am->mName.C_Str();
        mesh.material = materialBase + int(std::min(am->mMaterialIndex, ai->mNumMaterials ? ai->mNumMaterials - 1 : 0));
        mesh.vertices.resize(am->mNumVertices);
        for (unsigned v = 0; v < am->mNumVertices; ++v) {
            Vertex& o = mesh.vertices[v];
            o.position = {am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z};
            o.normal = am->mNormals ? glm::vec3(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z) : glm::vec3(0, 1, 0);
            if (!std::isfinite(o.normal.x + o.normal.y + o.normal.z) || glm::length(o.normal) < 1e-6f) o.normal = {0, 1, 0};
            o.normal = glm::normalize(o.normal);
            o.uv = am->mTextureCoords[0] ? glm::vec2(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y) : glm::vec2(0);
            if (!std::isfinite(o.position.x + o.position.y + o.position.z))
                throw Error(path.string(), fmt::format("mesh '{}' has a non-finite vertex position", mesh.name));
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
            const aiFace& face = am->mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (int k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= am->mNumVertices) throw Error(path.string(), "index out of range");
                mesh.indices.push_back(face.mIndices[k]);
            }
        }
        // Tangents from UVs, ours rather than assimp's so handedness is always set.
        computeTangents(mesh);
        return mesh;
    }

    // Every triangle mesh into the scene (meshIndex maps assimp's to ours, -1 for the rest), within
    // the vertex and index limits.
    void convertMeshes(int materialBase) {
        size_t total = 0, totalIndices = 0;
        for (unsigned i = 0; i < ai->mNumMeshes; ++i) {
            const aiMesh* am = ai->mMeshes[i];
            if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am->mNumFaces == 0) {
                meshIndex.push_back(-1);
                continue;
            }
            total += am->mNumVertices;
            if (total > limits().maxVertices)
                throw Error(path.string(), fmt::format("more than the limit of {} vertices", limits().maxVertices));
            totalIndices += size_t(am->mNumFaces) * 3;
            if (totalIndices > limits().maxIndices)
                throw Error(path.string(), fmt::format("more than the limit of {} indices", limits().maxIndices));
            scene.meshes.push_back(convertMesh(am, materialBase));
            meshIndex.push_back(int(scene.meshes.size() - 1));
        }
    }

    void setBounds(ImportedModel& out) const {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (auto& [mi, m] : out.parts)
            for (const Vertex& v : scene.meshes[size_t(mi)].vertices) {
                glm::vec3 p = glm::vec3(m * glm::vec4(v.position, 1.0f));
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
        out.boundsMin = lo;
        out.boundsMax = hi;
    }

    ImportedModel run() {
        importFile();
        std::string ext = path.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        bool gltf = ext == ".gltf" || ext == ".glb";
        int materialBase = int(scene.materials.size());
        for (unsigned i = 0; i < ai->mNumMaterials; ++i) scene.materials.push_back(material(ai->mMaterials[i], gltf));
        if (ai->mNumMaterials == 0) scene.materials.push_back(Material{});
        convertMeshes(materialBase);

        ImportedModel out;
        auto tree = std::make_shared<NodeTree>();
        nodes(ai->mRootNode, -1, glm::mat4(1.0f), out, *tree, 0, nodeName.empty());
        out.clips = importClips(ai, *tree, path);
        out.tree = std::move(tree);
        if (out.parts.empty())
            throw Error(path.string(), nodeName.empty() ? "model has no triangle meshes"
                                                        : fmt::format("no node named '{}' with triangle meshes", nodeName));
        setBounds(out);
        log::debug("{}: {} meshes, {} instances, bounds ({:.3g}, {:.3g}, {:.3g}) .. ({:.3g}, {:.3g}, {:.3g})", path.string(),
                   meshIndex.size(), out.parts.size(), out.boundsMin.x, out.boundsMin.y, out.boundsMin.z, out.boundsMax.x, out.boundsMax.y,
                   out.boundsMax.z);
        return out;
    }
};

}  // namespace

ImportedModel importModel(Scene& scene, const fs::path& path, const std::string& node) {
    Importer imp{scene, path, node};
    return imp.run();
}

}  // namespace afterglow
