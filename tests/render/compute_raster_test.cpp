// Facts about the compute rasterizer's pixels (render/compute_raster.h): coverage exactly as
// Vulkan's top-left rule predicts, shared edges covered once, agreement with the hardware
// rasterizer (ids, depth, near-plane crossings, nearly coplanar surfaces), the binned path for
// large triangles, and the shadow map.
#include "render/compute_raster.h"

#include <fmt/format.h>

#include <cstring>

#include "common/scene_data.hlsli"
#include "core/math.h"
#include "gpu/pipeline.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;
using render::SceneGpu;

namespace {

gpu::PipelineCache& pipelineCache() {
    static gpu::PipelineCache cache(context(), compiler());
    return cache;
}

struct Raster {
    uint32_t w = 0, h = 0;
    std::vector<uint32_t> id;
    std::vector<float> depth;
};

// Each mesh's triangles get their own vertices, so the hardware reference can tell triangles
// apart by vertex index (tests/render/compute_raster_test.hlsl).
void deindex(Scene& s) {
    for (Mesh& m : s.meshes) {
        std::vector<Vertex> v;
        for (uint32_t i : m.indices) v.push_back(m.vertices[i]);
        m.vertices = v;
        for (uint32_t i = 0; i < m.indices.size(); ++i) m.indices[i] = i;
    }
}

// A scene of one mesh per triangle list, each instanced once with an identity transform.
Scene triangleScene(const std::vector<std::vector<glm::vec3>>& meshes, bool twoSided = true) {
    Scene s;
    Material m;
    m.doubleSided = twoSided;
    s.materials.push_back(m);
    for (const auto& tris : meshes) {
        Mesh mesh;
        for (glm::vec3 p : tris) {
            mesh.indices.push_back(uint32_t(mesh.vertices.size()));
            mesh.vertices.push_back({p, {0, 0, 1}, {1, 0, 0, 1}, {0, 0}});
        }
        s.instances.push_back({int(s.meshes.size()), glm::mat4(1.0f)});
        s.meshes.push_back(mesh);
    }
    return s;
}

// Uploads `s` with the camera's view and projection in the frame and instance buffers.
void upload(const Scene& s, const glm::mat4& view, const glm::mat4& proj, SceneGpu& g) {
    render::uploadScene(context(), s, g);
    std::vector<shader::InstanceData> inst(std::max<size_t>(1, s.instances.size()));
    for (size_t i = 0; i < s.instances.size(); ++i) {
        inst[i].modelView = view * s.instances[i].transform;
        inst[i].modelViewProj = proj * inst[i].modelView;
    }
    g.camera.instances.write(inst.data(), inst.size() * sizeof(inst[0]));
    shader::FrameConstants f{};
    f.view = view;
    f.invView = glm::inverse(view);
    if (g.hasShadow) f.shadowFromView = render::shadowViewProj(g, s.lights[size_t(g.shadowLight)]) * f.invView;
    g.camera.frameUbo.write(&f, sizeof(f));
}

void addReadback(graph::RenderGraph& graph, graph::ResourceId r, gpu::Buffer& buf, VkImageAspectFlags aspect) {
    uint32_t w = graph.resource(r).width, h = graph.resource(r).height;
    graph
        .addPass("readback", graph::PassKind::Transfer,
                 [&](graph::PassBuilder& b) {
                     b.read(r, graph::Usage::TransferSrc);
                     b.sideEffect();
                 })
        .execute([=, &buf](graph::PassContext& p) {
            VkBufferImageCopy c{};
            c.imageSubresource = {aspect, 0, 0, 1};
            c.imageExtent = {w, h, 1};
            vkCmdCopyImageToBuffer(p.cmd, p.image(r).handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.handle(), 1, &c);
        });
}

template <class T>
std::vector<T> mappedAs(const gpu::Buffer& b, size_t n) {
    std::vector<T> v(n);
    std::memcpy(v.data(), b.mapped(), n * sizeof(T));
    return v;
}

// Runs `add` (which adds the passes making an id and a depth image) in a graph over `s`.
using AddPasses = std::function<render::VisibilityImages(render::ScenePassContext&, SceneGpu&)>;
// With `words`, also the compute rasterizer's per-sample words (render::readComputeRasterWords);
// multisampled images are not read back (a copy to a buffer takes single-sample images only).
Raster run(const Scene& s, const glm::mat4& view, const glm::mat4& proj, uint32_t w, uint32_t h, const AddPasses& add,
           render::ComputeRasterCounters* counters = nullptr, std::vector<uint64_t>* words = nullptr) {
    gpu::Context& ctx = context();
    gpu::Samplers samplers(ctx);
    SceneGpu g;
    upload(s, view, proj, g);
    graph::RenderGraph graph(ctx);
    render::ScenePassContext sp{ctx, pipelineCache(), samplers, graph, g, s};
    render::VisibilityImages vis = add(sp, g);
    gpu::Buffer ids(ctx, size_t(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    gpu::Buffer depth(ctx, size_t(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    const bool multisampled = graph.resource(vis.depth).samples != VK_SAMPLE_COUNT_1_BIT;
    if (vis.id != vis.depth && !multisampled) addReadback(graph, vis.id, ids, VK_IMAGE_ASPECT_COLOR_BIT);  // a shadow map is depth only
    if (!multisampled)
        addReadback(graph, vis.depth, depth,
                    gpu::isDepthFormat(graph.resource(vis.depth).format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT);
    else
        graph
            .addPass("keep", graph::PassKind::Compute,
                     [&](graph::PassBuilder& b) {
                         b.read(vis.depth);
                         b.sideEffect();
                     })
            .execute([](graph::PassContext&) {});
    graph.compile();
    ctx.submitAndWait([&](VkCommandBuffer cmd) { graph.execute(cmd); });
    if (counters) *counters = render::readComputeRasterCounters(ctx, g, false);
    if (words) *words = render::readComputeRasterWords(ctx, g);
    return {w, h, mappedAs<uint32_t>(ids, size_t(w) * h), mappedAs<float>(depth, size_t(w) * h)};
}

Raster computeRaster(const Scene& s, const glm::mat4& view, const glm::mat4& proj, uint32_t w, uint32_t h,
                     render::ComputeRasterCounters* counters = nullptr) {
    return run(
        s, view, proj, w, h,
        [&](render::ScenePassContext& sp, SceneGpu&) {
            render::FrameShape f;
            f.width = f.renderWidth = w;
            f.height = f.renderHeight = h;
            return render::addComputeRasterPass(sp, f);
        },
        counters);
}

// The hardware reference: depth and ids from the fixed-function rasterizer, culling and front
// faces as the G-buffer pass sets them.
render::VisibilityImages addHardwarePass(render::ScenePassContext& sp, SceneGpu& g, uint32_t w, uint32_t h) {
    std::array<const gpu::Pipeline*, 2> pipes{};
    for (int twoSided = 0; twoSided < 2; ++twoSided) {
        gpu::Pipeline::GraphicsDesc d;
        std::string file = std::string(AFTERGLOW_SOURCE_DIR) + "/tests/render/compute_raster_test.hlsl";
        d.vertex = {file, "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}};
        d.fragment = {file, "psMain", VK_SHADER_STAGE_FRAGMENT_BIT, {}};
        d.colorFormats = {VK_FORMAT_R32_UINT};
        d.depthFormat = render::kDepthFormat;
        d.cull = twoSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT;
        d.positionOnly = true;
        d.dynamicFrontFace = true;
        d.pushBytes = 16;
        pipes[size_t(twoSided)] = &sp.pipelines.graphics(fmt::format("compute_raster_test:{}", twoSided), d);
    }
    render::VisibilityImages vis;
    const Scene* s = &sp.scene;
    gpu::Context* ctx = &sp.ctx;
    sp.graph
        .addPass("hardware", graph::PassKind::Graphics,
                 [&](graph::PassBuilder& b) {
                     vis.id = b.create("hw.id", w, h, VK_FORMAT_R32_UINT, graph::Usage::ColorAttachment);
                     vis.depth = b.create("hw.depth", w, h, render::kDepthFormat, graph::Usage::DepthAttachment);
                 })
        .execute([=, &g](graph::PassContext& p) {
            render::beginRendering(p.cmd, {p.image(vis.id).view()}, p.image(vis.depth).view(), w, h);
            VkDeviceSize off = 0;
            VkBuffer vb = g.vertices.handle();
            vkCmdBindVertexBuffers(p.cmd, 0, 1, &vb, &off);
            vkCmdBindIndexBuffer(p.cmd, g.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
            uint32_t first = 0;
            for (size_t i = 0; i < s->instances.size(); ++i) {
                const Instance& in = s->instances[i];
                const gpu::Pipeline& pipe = *pipes[s->materials[size_t(s->meshes[size_t(in.mesh)].material)].doubleSided ? 1 : 0];
                gpu::bindPipeline(p.cmd, pipe);
                gpu::Descriptors().buffer(0, g.camera.instances.handle()).push(*ctx, p.cmd, pipe);
                bool mirrored = glm::determinant(glm::mat3(in.transform)) < 0.0f;
                vkCmdSetFrontFace(p.cmd, mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
                const auto& r = g.meshes[size_t(in.mesh)];
                uint32_t push[4] = {uint32_t(i), first, uint32_t(r.vertexOffset), 0};
                gpu::pushConstants(p.cmd, pipe, push, 16);
                vkCmdDrawIndexed(p.cmd, r.indexCount, 1, r.firstIndex, r.vertexOffset, 0);
                first += r.indexCount / 3;
            }
            vkCmdEndRendering(p.cmd);
        });
    return vis;
}

Raster hardwareRaster(const Scene& s, const glm::mat4& view, const glm::mat4& proj, uint32_t w, uint32_t h) {
    return run(s, view, proj, w, h, [&](render::ScenePassContext& sp, SceneGpu& g) { return addHardwarePass(sp, g, w, h); });
}

// Pixels whose ids differ; where they agree, the largest relative depth difference and the
// pixels over 1e-6 (the two evaluate the depth plane in different orders: float cancellation on
// steep planes far from their reference vertex reaches a few 1e-6 on either side).
// The worst pixel is kept to say where a device's convention differs (docs/geometry.md).
struct Agreement {
    size_t differing = 0, depthOver1e6 = 0;
    double maxDepthError = 0;
    size_t worst = 0;
    float worstA = 0, worstB = 0;
    std::string describe(uint32_t w) const {
        return fmt::format("{} ids differ, {} depths over 1e-6, max relative depth error {:.3g} at ({}, {}): {:.9g} against {:.9g}",
                           differing, depthOver1e6, maxDepthError, worst % w, worst / w, worstA, worstB);
    }
};
Agreement compare(const Raster& a, const Raster& b) {
    Agreement r;
    for (size_t i = 0; i < a.id.size(); ++i) {
        if (a.id[i] != b.id[i]) {
            ++r.differing;
        } else if (a.id[i] != 0) {
            double e = std::abs(double(a.depth[i]) - b.depth[i]) / std::max(1e-30, double(b.depth[i]));
            if (e > r.maxDepthError) r.maxDepthError = e, r.worst = i, r.worstA = a.depth[i], r.worstB = b.depth[i];
            r.depthOver1e6 += e > 1e-6;
        }
    }
    return r;
}

// ---- the CPU's coverage: Vulkan's rules, written independently of the shader ----

// Window coordinates snapped to 8 sub-pixel bits.
glm::i64vec2 snap(glm::vec2 p) { return {std::llround(double(p.x) * 256), std::llround(double(p.y) * 256)}; }

// Whether pixel (x, y)'s centre (or the point `at` within it, in 1/256 pixel) is inside the
// triangle of window-space vertices (a, b, c), of either winding: inside every edge, or on a top
// or left one (Vulkan spec, "Polygon Rasterization").
bool covers(glm::vec2 a, glm::vec2 b, glm::vec2 c, int x, int y, glm::ivec2 at = {128, 128}) {
    glm::i64vec2 v[3] = {snap(a), snap(b), snap(c)};
    glm::i64vec2 p{int64_t(x) * 256 + at.x, int64_t(y) * 256 + at.y};
    auto cross = [](glm::i64vec2 o, glm::i64vec2 q, glm::i64vec2 r) { return (q.x - o.x) * (r.y - o.y) - (q.y - o.y) * (r.x - o.x); };
    int64_t area = cross(v[0], v[1], v[2]);
    if (area == 0) return false;
    if (area < 0) std::swap(v[1], v[2]);
    for (int e = 0; e < 3; ++e) {
        glm::i64vec2 s = v[e], t = v[(e + 1) % 3];
        int64_t f = cross(s, t, p);
        // With y down and a positive area, a top edge runs +x, a left edge runs up (-y).
        bool topLeft = (t.y - s.y < 0) || (t.y == s.y && t.x - s.x > 0);
        if (f < 0 || (f == 0 && !topLeft)) return false;
    }
    return true;
}

// Window coordinates (pixels) to clip space at depth z with w = 1 (identity matrices).
glm::vec3 toClip(glm::vec2 p, uint32_t w, uint32_t h, float z = 0.5f) { return {p.x / float(w) * 2 - 1, p.y / float(h) * 2 - 1, z}; }

std::vector<glm::vec3> clipTriangle(glm::vec2 a, glm::vec2 b, glm::vec2 c, uint32_t w, uint32_t h, float z = 0.5f) {
    return {toClip(a, w, h, z), toClip(b, w, h, z), toClip(c, w, h, z)};
}

glm::mat4 cameraView(const Camera& c) { return viewMatrix(c.position, c.target); }
glm::mat4 cameraProj(const Camera& c, uint32_t w, uint32_t h) {
    return perspectiveReversedZ(glm::radians(c.fov), float(w) / float(h), c.zNear, c.zFar);
}

const glm::mat4 kIdentity(1.0f);

}  // namespace

class ComputeRaster : public GpuTest {};

TEST_F(ComputeRaster, TriangleCoversThePixelsTheTopLeftRulePredicts) {
    const uint32_t W = 32, H = 32;
    // Vertices on pixel centres and on the sub-pixel grid, so edges pass exactly through
    // centres and the tie-breaking rule decides; both windings; a horizontal and a vertical edge.
    const std::vector<std::array<glm::vec2, 3>> shapes = {
        {{{2.5f, 2.5f}, {20.5f, 2.5f}, {2.5f, 18.5f}}},    // top and left edges through centres
        {{{28.5f, 3.5f}, {28.5f, 25.5f}, {9.5f, 25.5f}}},  // right and bottom edges through centres
        {{{3.25f, 29.0f}, {15.75f, 1.5f}, {30.0f, 20.125f}}},
        {{{5.0f, 5.0f}, {27.0f, 11.0f}, {11.0f, 27.0f}}},  // slopes 3:11 through lattice points
    };
    const float offsets[] = {0.0f, 1.0f / 256, 0.5f, 0.25f, 127.0f / 256, 0.75f + 3.0f / 256};
    for (const auto& t : shapes)
        for (float o : offsets)
            for (int winding = 0; winding < 2; ++winding) {
                glm::vec2 a = t[0] + o, b = t[winding ? 2 : 1] + o, c = t[winding ? 1 : 2] + o;
                Scene s = triangleScene({clipTriangle(a, b, c, W, H)});
                Raster r = computeRaster(s, kIdentity, kIdentity, W, H);
                size_t wrong = 0, covered = 0;
                for (uint32_t y = 0; y < H; ++y)
                    for (uint32_t x = 0; x < W; ++x) {
                        bool expect = covers(a, b, c, int(x), int(y));
                        covered += expect;
                        wrong += (r.id[y * W + x] == 1) != expect;
                    }
                EXPECT_GT(covered, 10u);
                EXPECT_EQ(wrong, 0u) << "offset " << o << " winding " << winding << " vertex " << a.x << "," << a.y;
                if (o == offsets[2] && winding == 0) { EXPECT_EQ(compare(r, hardwareRaster(s, kIdentity, kIdentity, W, H)).differing, 0u); }
            }
}

// With MSAA every sample is covered by the rule at its own standard location (Vulkan spec,
// "Multisampling": 4× at (6, 2), (14, 6), (2, 10), (10, 14) sixteenths of a pixel), including the
// samples of pixels whose centre the triangle misses.
TEST_F(ComputeRaster, EverySampleIsCoveredAsTheTopLeftRulePredictsAtItsLocation) {
    const uint32_t W = 32, H = 32;
    const std::vector<std::array<glm::vec2, 3>> shapes = {
        {{{2.5f, 2.5f}, {20.5f, 2.5f}, {2.5f, 18.5f}}},
        {{{3.25f, 29.0f}, {15.75f, 1.5f}, {30.0f, 20.125f}}},
        {{{5.0f + 6.0f / 16, 5.125f}, {27.0f, 11.0f + 10.0f / 16}, {11.0f + 2.0f / 16, 27.0f}}},  // edges through samples
    };
    const std::map<int, std::vector<glm::ivec2>> locations = {{2, {{12, 12}, {4, 4}}},
                                                              {4, {{6, 2}, {14, 6}, {2, 10}, {10, 14}}},
                                                              {8, {{9, 5}, {7, 11}, {13, 9}, {5, 3}, {3, 13}, {1, 7}, {11, 15}, {15, 1}}}};
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(context().physicalDevice(), &props);
    int tested = 0;
    for (const auto& [n, at] : locations) {
        if (!(props.limits.storageImageSampleCounts & uint32_t(n))) continue;  // lavapipe: 4 only
        ++tested;
        for (const auto& t : shapes)
            for (int winding = 0; winding < 2; ++winding) {
                glm::vec2 a = t[0], b = t[winding ? 2 : 1], c = t[winding ? 1 : 2];
                Scene s = triangleScene({clipTriangle(a, b, c, W, H)});
                std::vector<uint64_t> words;
                run(
                    s, kIdentity, kIdentity, W, H,
                    [&](render::ScenePassContext& sp, SceneGpu&) {
                        render::FrameShape f;
                        f.width = f.renderWidth = W;
                        f.height = f.renderHeight = H;
                        f.samples = VkSampleCountFlagBits(n);
                        return render::addComputeRasterPass(sp, f);
                    },
                    nullptr, &words);
                ASSERT_EQ(words.size(), size_t(W) * H * size_t(n));
                size_t wrong = 0, covered = 0, edgeOnly = 0;
                for (uint32_t y = 0; y < H; ++y)
                    for (uint32_t x = 0; x < W; ++x)
                        for (int k = 0; k < n; ++k) {
                            bool expect = covers(a, b, c, int(x), int(y), at[size_t(k)] * 16);
                            covered += expect;
                            edgeOnly += expect && !covers(a, b, c, int(x), int(y));
                            wrong += (words[(y * W + x) * size_t(n) + size_t(k)] != 0) != expect;
                        }
                EXPECT_GT(edgeOnly, 0u) << "some covered samples lie in pixels whose centre is not";
                EXPECT_EQ(wrong, 0u) << n << " samples, winding " << winding << ", vertex " << a.x << "," << a.y << " (" << covered
                                     << " covered)";
            }
    }
    EXPECT_GT(tested, 0) << "the device has multisampled storage images of 2, 4 or 8 samples";
}

TEST_F(ComputeRaster, SharedEdgeCoversEveryPixelExactlyOnce) {
    const uint32_t W = 32, H = 32;
    // Quads split along diagonals of several slopes, at several sub-pixel offsets; each half
    // rasterized alone, so a pixel drawn twice or not at all shows in the sum.
    const std::vector<std::array<glm::vec2, 4>> quads = {
        {{{2, 2}, {30, 2}, {30, 30}, {2, 30}}},           // slope 1
        {{{1.5f, 4}, {31, 1.5f}, {29, 31}, {3, 27.5f}}},  // irregular
        {{{4, 1}, {28, 6}, {27, 31}, {1, 25}}},
        {{{16, 0.5f}, {31.5f, 16}, {16, 31.5f}, {0.5f, 16}}},  // a diamond: edges through lattice points
    };
    for (const auto& q : quads)
        for (float o : {0.0f, 0.5f, 1.0f / 256, 0.3f}) {
            glm::vec2 a = q[0] + o, b = q[1] + o, c = q[2] + o, d = q[3] + o;
            Raster first = computeRaster(triangleScene({clipTriangle(a, b, c, W, H)}), kIdentity, kIdentity, W, H);
            Raster second = computeRaster(triangleScene({clipTriangle(a, c, d, W, H)}), kIdentity, kIdentity, W, H);
            size_t twice = 0, gaps = 0, outside = 0;
            for (uint32_t y = 0; y < H; ++y)
                for (uint32_t x = 0; x < W; ++x) {
                    int n = (first.id[y * W + x] != 0) + (second.id[y * W + x] != 0);
                    bool inQuad = covers(a, b, c, int(x), int(y)) || covers(a, c, d, int(x), int(y));
                    twice += n > 1;
                    gaps += inQuad && n == 0;
                    outside += !inQuad && n > 0;
                }
            EXPECT_EQ(twice, 0u) << "offset " << o;
            EXPECT_EQ(gaps, 0u) << "offset " << o;
            EXPECT_EQ(outside, 0u) << "offset " << o;
        }
}

// The depth bound against the device's own depth pass: `bound` (lavapipe's, and any device's not
// yet measured), or on NVIDIA's driver `nvidia`. There a residual remains that no convention
// tried has explained (docs/geometry.md, issue 35): on an H100 and an H200 (driver 580) 1.32e-5
// on 7 of the demo's 14 400 pixels, all at its left edge, and 1.05e-4 on every pixel of the
// grazing floor; the ids agree exactly. The bounds are twice those; the wrong convention this
// test caught there (unsnapped depth planes: 7.1e-4 on the demo, 2.7e-2 on the floor) is 27 and
// 128 times over them.
static double depthBoundFor(double bound, double nvidia) {
    return context().info().driverId == VK_DRIVER_ID_NVIDIA_PROPRIETARY ? nvidia : bound;
}

TEST_F(ComputeRaster, AgreesWithTheHardwareOnTheDemoScene) {
    const uint32_t W = 160, H = 90;
    Scene s = parseScene(demoSceneDocument(), {});
    deindex(s);
    glm::mat4 view = cameraView(s.camera), proj = cameraProj(s.camera, W, H);
    Raster sw = computeRaster(s, view, proj, W, H), hw = hardwareRaster(s, view, proj, W, H);
    Agreement a = compare(sw, hw);
    size_t drawn = size_t(std::count_if(hw.id.begin(), hw.id.end(), [](uint32_t i) { return i != 0; }));
    RecordProperty("differing", std::to_string(a.differing));
    RecordProperty("max_depth_error", fmt::format("{:.3g}", a.maxDepthError));
    fmt::print("demo {}x{}: {}\n", W, H, a.describe(W));
    EXPECT_GT(drawn, size_t(W * H / 4));
    EXPECT_LE(a.differing, size_t(W * H / 1000)) << a.differing << " of " << W * H << " pixels differ";
    EXPECT_LT(a.maxDepthError, depthBoundFor(1e-5, 2.6e-5));
}

TEST_F(ComputeRaster, TrianglesCrossingTheNearPlaneMatchTheHardware) {
    const uint32_t W = 160, H = 90;
    // A floor from under the eye to the horizon, a one-sided box the near plane cuts through,
    // and a mirrored one (its winding flips).
    Json doc = {{"models",
                 {{{"shape", "plane"}, {"scale", 200.0}, {"position", {0, -0.5, 0}}},
                  {{"shape", "box"}, {"position", {0.3, 0, 0.05}}, {"rotation", {30, 20, 0}}},
                  {{"shape", "box"}, {"position", {-1.5, 0.2, 3}}, {"scale", {-1, 1, 1}}}}},
                {"camera", {{"position", {0, 0, 0}}, {"target", {0, -0.1, 1}}, {"fov", 70.0}, {"near", 0.1}}}};
    Scene s = parseScene(doc, {});
    deindex(s);
    glm::mat4 view = cameraView(s.camera), proj = cameraProj(s.camera, W, H);
    Raster sw = computeRaster(s, view, proj, W, H), hw = hardwareRaster(s, view, proj, W, H);
    Agreement a = compare(sw, hw);
    RecordProperty("differing", std::to_string(a.differing));
    fmt::print("near plane {}x{}: {}\n", W, H, a.describe(W));
    EXPECT_LE(a.differing, size_t(W * H / 1000)) << a.differing << " of " << W * H << " pixels differ";
    EXPECT_LT(a.maxDepthError, 1e-5);
}

TEST_F(ComputeRaster, NearlyCoplanarSurfacesOrderAsInTheHardware) {
    const uint32_t W = 64, H = 48;
    // Two facing quads 1e-4 apart at distance 10, drawn nearer-first and nearer-last.
    auto quad = [](float z, float r) {
        return std::vector<glm::vec3>{{-r, -r, z}, {r, r, z}, {r, -r, z}, {-r, -r, z}, {-r, r, z}, {r, r, z}};
    };
    Camera cam;
    cam.position = {0, 0, 0};
    cam.target = {0, 0, 1};
    glm::mat4 view = cameraView(cam), proj = cameraProj(cam, W, H);
    for (bool nearFirst : {true, false}) {
        Scene s =
            nearFirst ? triangleScene({quad(10.0f, 3.0f), quad(10.0001f, 4.0f)}) : triangleScene({quad(10.0001f, 4.0f), quad(10.0f, 3.0f)});
        Raster sw = computeRaster(s, view, proj, W, H), hw = hardwareRaster(s, view, proj, W, H);
        EXPECT_EQ(compare(sw, hw).differing, 0u) << "near first " << nearFirst;
        uint32_t nearIds = nearFirst ? 1u : 3u;  // the nearer quad's two triangles: ids 1, 2 or 3, 4
        uint32_t centre = sw.id[(H / 2) * W + W / 2];
        EXPECT_TRUE(centre == nearIds || centre == nearIds + 1) << centre;
    }
}

TEST_F(ComputeRaster, ScreenFillingTriangleGoesThroughTheBinsAndCoversEverything) {
    const uint32_t W = 150, H = 86;  // not multiples of the 16-pixel tile
    Scene s = triangleScene({{{-1.2f, -1.2f, 0.5f}, {3.5f, -1.2f, 0.5f}, {-1.2f, 3.5f, 0.5f}}});
    render::ComputeRasterCounters n;
    Raster r = computeRaster(s, kIdentity, kIdentity, W, H, &n);
    EXPECT_EQ(size_t(std::count(r.id.begin(), r.id.end(), 1u)), size_t(W) * H);
    EXPECT_EQ(n.large, 1u);
    EXPECT_EQ(n.pairs, ((W + 15) / 16) * ((H + 15) / 16));
    EXPECT_EQ(n.largeOverflow + n.pairOverflow, 0u);
    for (float d : r.depth) ASSERT_EQ(d, 0.5f);
}

// The large-triangle path (queue, bin, tile) against the hardware on the shapes that stress it:
// a screen-filling quad with sloped depth, a floor seen at a grazing angle (long thin tiles of
// coverage, depth changing fast toward the horizon), and one triangle spanning a 4K frame (more
// tiles than any bin stage workgroup has threads, 2160 rows).
TEST_F(ComputeRaster, LargeTrianglesMatchTheHardware) {
    struct Case {
        std::string name;
        Scene scene;
        glm::mat4 view, proj;
        uint32_t w, h;
        double depthBound = 1e-5;
    };
    std::vector<Case> cases;
    cases.push_back({"screen-filling quad",
                     triangleScene({{{-1.05f, -1.05f, 0.2f}, {1.05f, -1.05f, 0.5f}, {1.05f, 1.05f, 0.8f}},
                                    {{-1.05f, -1.05f, 0.2f}, {1.05f, 1.05f, 0.8f}, {-1.05f, 1.05f, 0.5f}}}),
                     kIdentity, kIdentity, 160, 90});
    Camera low;
    low.position = {0, 0.02f, 0};
    low.target = {0, 0.015f, 1};
    Scene floor = parseScene(Json{{"models", {{{"shape", "plane"}, {"scale", 400.0}}}}}, {});
    deindex(floor);
    // The floor is clipped at the near plane under the eye, and its far pixels' depth (≈0.002)
    // is extrapolated ~500 times the near distance from the clipped vertices: lavapipe's own
    // depth there is 2.8e-5 from the exact plane (computed in double from the unclipped
    // triangle), so the bound is 1e-4 here.
    cases.push_back({"grazing floor", floor, cameraView(low), cameraProj(low, 160, 90), 160, 90, depthBoundFor(1e-4, 2.1e-4)});
    cases.push_back({"4K triangle", triangleScene({{{-1.0f, -1.0f, 0.9f}, {3.0f, -1.0f, 0.1f}, {-1.0f, 3.0f, 0.5f}}}), kIdentity, kIdentity,
                     3840, 2160});
    for (const Case& c : cases) {
        render::ComputeRasterCounters n;
        Raster sw = computeRaster(c.scene, c.view, c.proj, c.w, c.h, &n), hw = hardwareRaster(c.scene, c.view, c.proj, c.w, c.h);
        Agreement a = compare(sw, hw);
        size_t drawn = size_t(std::count_if(hw.id.begin(), hw.id.end(), [](uint32_t i) { return i != 0; }));
        fmt::print("{} {}x{}: {} drawn, {} large, {} pairs; {}\n", c.name, c.w, c.h, drawn, n.large, n.pairs, a.describe(c.w));
        EXPECT_GT(drawn, size_t(c.w) * c.h / 5) << c.name;
        EXPECT_GE(n.large, 1u) << c.name << ": the binned path ran";
        EXPECT_EQ(n.largeOverflow + n.pairOverflow, 0u) << c.name;
        EXPECT_EQ(a.differing, 0u) << c.name;
        EXPECT_LT(a.maxDepthError, c.depthBound) << c.name;
    }
}

TEST_F(ComputeRaster, ShadowMapEqualsTheHardwareOne) {
    Scene s = parseScene(demoSceneDocument(), {});
    bool hasShadow = false;
    for (const Light& l : s.lights) hasShadow |= l.type == Light::Type::Directional && l.shadow;
    ASSERT_TRUE(hasShadow) << "the demo scene's sun casts the shadow";
    const uint32_t size = 256;
    auto shadowDepth = [&](bool compute) {
        Raster r = run(s, cameraView(s.camera), cameraProj(s.camera, 16, 9), size, size, [&](render::ScenePassContext& sp, SceneGpu&) {
            graph::ResourceId m = compute ? render::addComputeShadowPass(sp, size) : render::addShadowPass(sp, size);
            return render::VisibilityImages{m, m};
        });
        return r.depth;
    };
    std::vector<float> sw = shadowDepth(true), hw = shadowDepth(false);
    size_t differing = 0, lit = 0;
    for (size_t i = 0; i < sw.size(); ++i) {
        differing += std::abs(sw[i] - hw[i]) > 1e-5f;
        lit += hw[i] > 0;
    }
    RecordProperty("differing", std::to_string(differing));
    EXPECT_GT(lit, sw.size() / 4);
    EXPECT_LE(differing, sw.size() / 1000);
}

// SSR's back-face depth through the rasterizer: the hardware pass's (front faces culled, double-
// sided and alpha-masked materials left out). The demo plus a double-sided and an alpha-masked
// box in front of the camera, which both must leave out (their back faces would hide what lies
// behind). The bound is the grazing floor's (LargeTrianglesMatchTheHardware): the floor slab's
// underside is seen at a grazing angle.
TEST_F(ComputeRaster, BackFaceDepthEqualsTheHardwareOne) {
    const uint32_t W = 160, H = 90;
    Json doc = demoSceneDocument();
    doc["models"].push_back({{"shape", "box"}, {"position", {-0.6, 0.6, -2.5}}, {"material", {{"double_sided", true}}}});
    doc["models"].push_back({{"shape", "box"}, {"position", {0.6, 0.6, -2.5}}, {"material", {{"alpha_mask", true}}}});
    Scene s = parseScene(doc, {});
    glm::mat4 view = cameraView(s.camera), proj = cameraProj(s.camera, W, H);
    auto backDepth = [&](bool compute) {
        Raster r = run(s, view, proj, W, H, [&](render::ScenePassContext& sp, SceneGpu&) {
            render::FrameShape f;
            f.width = f.renderWidth = W;
            f.height = f.renderHeight = H;
            graph::ResourceId d = compute ? render::addComputeBackDepthPass(sp, f) : render::addBackDepthPass(sp, f);
            return render::VisibilityImages{d, d};
        });
        return r.depth;
    };
    std::vector<float> sw = backDepth(true), hw = backDepth(false);
    size_t coverageDiffers = 0, drawn = 0;
    double worst = 0;
    for (size_t i = 0; i < sw.size(); ++i) {
        drawn += hw[i] > 0;
        if ((sw[i] > 0) != (hw[i] > 0)) ++coverageDiffers;
        else if (hw[i] > 0) worst = std::max(worst, std::abs(double(sw[i]) - hw[i]) / hw[i]);
    }
    RecordProperty("coverage_differs", std::to_string(coverageDiffers));
    RecordProperty("max_depth_error", fmt::format("{:.3g}", worst));
    EXPECT_GT(drawn, size_t(W * H / 20)) << "the demo's closed objects show back faces";
    EXPECT_LE(coverageDiffers, size_t(W * H / 1000));
    EXPECT_LT(worst, 1e-4);
}

TEST_F(ComputeRaster, RefusesWhatItCannotDo) {
    EXPECT_EQ(render::computeRasterMissing(false, true), "shaderInt64");
    EXPECT_EQ(render::computeRasterMissing(false, false), "shaderInt64");
    EXPECT_EQ(render::computeRasterMissing(true, false), "shaderBufferInt64Atomics");
    EXPECT_EQ(render::computeRasterMissing(true, true), "");
    std::string missing = "?";
    EXPECT_TRUE(render::computeRasterSupported(context(), &missing)) << "lavapipe has both 64-bit features";
    EXPECT_EQ(missing, "");
    EXPECT_NO_THROW(render::checkTriangleIdBudget(0xfffffffeull));
    std::string e = errorOf([] { render::checkTriangleIdBudget(0xffffffffull); });
    EXPECT_NE(e.find("render.geometry"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    // A sample count it has no locations for: refused, naming the setting.
    Scene s = triangleScene({clipTriangle({1, 1}, {8, 1}, {1, 8}, 16, 16)});
    gpu::Samplers samplers(context());
    SceneGpu g;
    upload(s, kIdentity, kIdentity, g);
    graph::RenderGraph graph(context());
    render::ScenePassContext sp{context(), pipelineCache(), samplers, graph, g, s};
    render::FrameShape f;
    f.width = f.renderWidth = f.height = f.renderHeight = 16;
    f.samples = VK_SAMPLE_COUNT_16_BIT;
    e = errorOf([&] { render::addComputeRasterPass(sp, f); });
    EXPECT_NE(e.find("render.msaa_samples"), std::string::npos) << e;
}
