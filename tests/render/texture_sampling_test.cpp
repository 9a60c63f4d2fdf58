// Facts about how materials meet the rasteriser: each texture is sampled with its own glTF wrap
// and filter modes, and a mirroring transform (negative scale, in the scene file or in the
// model's node hierarchy) keeps the outside of the model facing out.
#include <fstream>

#include "core/math.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;
namespace fs = std::filesystem;

namespace {

template <class T>
void append(std::string& bin, std::initializer_list<T> values) {
    for (T v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// A 2×1 quad in the XY plane facing the camera at -Z (counter-clockwise as it sees it), u running
// 0..2 across it, emissive from a 2×1 texture (left texel red, right green) sampled as `sampler`
// says; its node scaled by `nodeScale`. Written as quad.gltf + quad.bin + rg.png into `dir`.
void writeQuad(const fs::path& dir, const Json& sampler, glm::vec3 nodeScale = glm::vec3(1)) {
    std::string bin;
    append<float>(bin, {-1, -0.5f, 0, 1, -0.5f, 0, 1, 0.5f, 0, -1, 0.5f, 0});  // positions
    append<float>(bin, {0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1});              // normals
    append<float>(bin, {0, 1, 2, 1, 2, 0, 0, 0});                              // uv
    append<uint16_t>(bin, {0, 2, 1, 0, 3, 2});
    std::ofstream(dir / "quad.bin", std::ios::binary) << bin;
    Image rg;
    rg.width = 2;
    rg.height = 1;
    rg.u8 = {255, 0, 0, 255, 0, 255, 0, 255};
    writePng(dir / "rg.png", rg);
    auto view = [](int offset, int length) { return Json{{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}}; };
    Json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", {{{"uri", "quad.bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews", {view(0, 48), view(48, 48), view(96, 32), view(128, 12)}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {-1, -0.5, 0}}, {"max", {1, 0.5, 0}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
          {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
          {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
        {"images", {{{"uri", "rg.png"}}}},
        {"samplers", {sampler}},
        {"textures", {{{"source", 0}, {"sampler", 0}}}},
        {"materials",
         {{{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}}},
           {"emissiveFactor", {1, 1, 1}},
           {"emissiveTexture", {{"index", 0}}}}}},
        {"meshes",
         {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}}}}}}},
        {"nodes", {{{"mesh", 0}, {"scale", {nodeScale.x, nodeScale.y, nodeScale.z}}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0}};
    std::ofstream(dir / "quad.gltf") << doc.dump();
}

Json quadScene(glm::vec3 scale = glm::vec3(1)) {
    return {{"models", {{{"path", "quad.gltf"}, {"scale", {scale.x, scale.y, scale.z}}}}},
            {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
            {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
            {"render", {{"ambient", 0.0}}}};
}

// 'R', 'G' or '?' for the colour where the quad's u is `u` (on its horizontal centre line).
char colourAtU(const Rendered& r, float u, uint32_t w, uint32_t h) {
    glm::vec3 p = projectToPixel(r.proj * r.view, glm::vec3(u - 1.0f, 0, 0), int(w), int(h));
    glm::vec3 c = hdrAt(r.frame.hdr, int(p.x), int(p.y));
    return c.r > 0.8f && c.g < 0.2f ? 'R' : c.g > 0.8f && c.r < 0.2f ? 'G' : '?';
}

std::string pattern(const Rendered& r, uint32_t w, uint32_t h) {
    std::string s;
    for (float u : {0.25f, 0.75f, 1.25f, 1.75f}) s += colourAtU(r, u, w, h);
    return s;
}

}  // namespace

class TextureSampling : public GpuTest {};

TEST_F(TextureSampling, WrapModesFollowTheGltfSampler) {
    const uint32_t W = 64, H = 36;
    // Nearest filtering, no mipmaps: each sample shows one texel.
    const std::pair<int, std::string> modes[] = {{10497, "RGRG"}, {33648, "RGGR"}, {33071, "RGGG"}};
    for (const auto& [wrap, expected] : modes) {
        TempDir dir;
        writeQuad(dir.path, {{"wrapS", wrap}, {"magFilter", 9728}, {"minFilter", 9728}});
        EXPECT_EQ(pattern(renderDoc(quadScene(), W, H, dir.path), W, H), expected) << "wrapS " << wrap;
    }
}

TEST_F(TextureSampling, MagnificationFilterFollowsTheGltfSampler) {
    const uint32_t W = 64, H = 36;
    TempDir dir;
    writeQuad(dir.path, {{"wrapS", 33071}, {"magFilter", 9729}, {"minFilter", 9729}});
    Rendered r = renderDoc(quadScene(), W, H, dir.path);
    // Linear: halfway between the texel centres (u = 0.5) the two colours mix.
    glm::vec3 p = projectToPixel(r.proj * r.view, glm::vec3(-0.5f, 0, 0), int(W), int(H));
    glm::vec3 c = hdrAt(r.frame.hdr, int(p.x), int(p.y));
    EXPECT_GT(c.r, 0.05f);
    EXPECT_GT(c.g, 0.05f);
}

TEST_F(TextureSampling, MirroringTransformsKeepTheOutsideFacingOut) {
    const uint32_t W = 64, H = 36;
    TempDir dir;
    writeQuad(dir.path, {{"wrapS", 10497}, {"magFilter", 9728}, {"minFilter", 9728}});
    EXPECT_EQ(pattern(renderDoc(quadScene(), W, H, dir.path), W, H), "RGRG") << "the unmirrored quad faces the camera";
    // Mirrored in x by the scene file: the single-sided quad stays visible, its texture mirrored.
    EXPECT_EQ(pattern(renderDoc(quadScene({-1, 1, 1}), W, H, dir.path), W, H), "GRGR");
    // Mirrored by the model's own node transform, and twice (no mirror at all).
    TempDir nodeDir;  // a new folder: the first quad's files are inputs of this run now
    writeQuad(nodeDir.path, {{"wrapS", 10497}, {"magFilter", 9728}, {"minFilter", 9728}}, {-1, 1, 1});
    EXPECT_EQ(pattern(renderDoc(quadScene(), W, H, nodeDir.path), W, H), "GRGR");
    EXPECT_EQ(pattern(renderDoc(quadScene({-1, 1, 1}), W, H, nodeDir.path), W, H), "RGRG");
}

TEST_F(TextureSampling, MirroredBoxLooksLikeTheBox) {
    // A lit box seen from a corner is symmetric in x: mirrored, it must look the same, not
    // inside-out (its far inner faces showing through culled near ones).
    auto doc = [](float sx) {
        return Json{{"models", {{{"shape", "box"}, {"scale", {sx, 1, 1}}, {"material", {{"base_color", {0.8, 0.8, 0.8}}}}}}},
                    {"lights", {{{"type", "directional"}, {"direction", {0, -1, 0.3}}, {"intensity", 2}}}},
                    {"environment", {{"color", {0, 0, 0}}, {"ibl", false}}},
                    {"camera", {{"position", {0, 1.5, -3}}, {"target", {0, 0, 0}}}},
                    {"render", {{"ambient", 0.1}}}};
    };
    const uint32_t W = 64, H = 36;
    Image a = renderDoc(doc(1), W, H).frame.hdr, b = renderDoc(doc(-1), W, H).frame.hdr;
    double diff = 0;
    for (size_t i = 0; i < a.f32.size(); ++i) diff += std::abs(a.f32[i] - b.f32[i]);
    EXPECT_LT(diff / double(a.f32.size()), 1e-3);
}
