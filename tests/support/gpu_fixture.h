#pragma once
#include <utility>
// Shared GPU test set-up: one Vulkan context (validation layer always on) for the whole test
// binary, a shader compiler with a cache in the build tree, and helpers to render scenes given
// as JSON. Every test checks that no validation message appeared while it ran.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <vector>

#include "asset/scene.h"
#include "core/error.h"
#include "core/sanitizer.h"
#include "gpu/context.h"
#include "gpu/shader.h"
#include "render/renderer.h"

namespace afterglow::test {

// The Khronos validation layer: on for every test of the Release suite (every message fails the
// test), off in the sanitizer builds: their set checks afterglow's own memory, which the layer
// (not instrumented by ASan) does not touch; it took about 10 s of the set's 345 s (docs/robustness.md).
inline constexpr bool kValidate = !AFTERGLOW_ASAN;
// The shadow map's and the G-buffer's pass names of a render.geometry path as a report names it
// ("geometry": auto resolved, which on a GPU is measured and may be any of the three).
inline std::pair<std::string, std::string> geometryPassNames(const std::string& geometry) {
    if (geometry == "compute") return {"compute_shadow", "compute_raster"};
    return {"shadow", geometry == "visibility" ? "visibility" : "gbuffer"};
}
// " --validate" for an afterglow command line, as kValidate says.
inline const char* validateFlag() { return kValidate ? " --validate" : ""; }

gpu::Context& context();
gpu::ShaderCompiler& compiler();

struct Rendered {
    render::FrameResult frame;
    glm::mat4 view, proj;
};

// Parses `doc` as a scene file (paths relative to `dir`) and renders one frame, reading back
// both the HDR and the 8-bit image. With `postEffects` false (tests of the scene passes) every
// post effect is off and tone mapping is a plain clamp, whatever the document says.
Rendered renderDoc(const Json& doc, uint32_t width, uint32_t height, const std::filesystem::path& dir = {}, bool postEffects = false);
// The same for a scene already loaded (its `post` block, camera and render settings as they are
// now): a test that renders one scene many ways loads its models once.
Rendered renderScene(const Scene& scene, uint32_t width, uint32_t height, bool postEffects = false);
inline Rendered renderWithPost(const Json& doc, uint32_t width, uint32_t height) { return renderDoc(doc, width, height, {}, true); }

// Renders `frames` frames of `scene` at width × height with exactly the post effects in
// `effects` on (the tone mapper off: clamp and encode) and returns the last display image.
// `tweak` adjusts the chain's settings first; `beforeFrame(i)` runs before frame i (motion).
Image renderEffects(Scene& scene, uint32_t width, uint32_t height, const std::string& effects, int frames = 1,
                    const std::function<void(post::ChainSettings&)>& tweak = {}, const std::function<void(int)>& beforeFrame = {});

// HDR pixel (linear RGB) and 8-bit pixel accessors.
glm::vec3 hdrAt(const Image& img, int x, int y);
glm::vec3 ldrAt(const Image& img, int x, int y);
// Mean absolute difference of two 8-bit images over RGB (of 255), over the pixels `mask`
// selects (all when empty).
double meanRgbError(const Image& a, const Image& b, const std::vector<bool>& mask = {});

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { before_ = context().validationMessages(); }
    void TearDown() override { EXPECT_EQ(context().validationMessages(), before_) << "validation messages during the test (see log)"; }

private:
    uint32_t before_ = 0;
};

// The message of the Error that `f` throws; "" when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) { return e.what(); }
    return "";
}

// Under ASan a model import's child process that reaches its memory limit cannot always fail
// cleanly: the sanitizer's own allocator dies when it cannot map memory, and its report can
// deadlock in the forked child. Either way the import stays contained: the child is reported as
// crashed or, once stuck, killed at the time limit. True for those two outcomes.
inline bool containedUnderAsan(const std::string& error) {
    return error.find("assimp crashed on it (signal") != std::string::npos ||
           error.find("assimp did not finish within the limit") != std::string::npos;
}

// The soak tests' leak measure: the floor (least value) of the samples in each run
// [bounds[k], bounds[k+1]), and how much each floor rose over the one before. A leak raises every
// floor; a block a driver holds for a while (lavapipe's 22-26 MiB one) raises one at most.
inline std::vector<double> floorRises(const std::vector<double>& samples, const std::vector<size_t>& bounds) {
    std::vector<double> floors, rises;
    for (size_t k = 0; k + 1 < bounds.size(); ++k)
        floors.push_back(*std::min_element(samples.begin() + long(bounds[k]), samples.begin() + long(bounds[k + 1])));
    for (size_t k = 1; k < floors.size(); ++k) rises.push_back(floors[k] - floors[k - 1]);
    return rises;
}

// A temporary directory, removed at destruction.
struct TempDir {
    TempDir();
    ~TempDir();
    std::filesystem::path path;
};

}  // namespace afterglow::test
