#include "support/gpu_fixture.h"

#include <unistd.h>

#include "core/math.h"

namespace afterglow::test {

gpu::Context& context() {
    static std::unique_ptr<gpu::Context> ctx = [] {
        gpu::ContextOptions o;
        o.validate = kValidate;
        return std::make_unique<gpu::Context>(o);
    }();
    return *ctx;
}

gpu::ShaderCompiler& compiler() {
    static gpu::ShaderCompiler sc(gpu::ShaderCompiler::defaultRoot(),
                                  std::filesystem::temp_directory_path() / "afterglow-test-shader-cache");
    return sc;
}

Rendered renderDoc(const Json& doc, uint32_t width, uint32_t height, const std::filesystem::path& dir, bool postEffects) {
    return renderScene(parseScene(doc, dir.empty() ? std::filesystem::path() : dir / "scene.json"), width, height, postEffects);
}

Rendered renderScene(const Scene& scene, uint32_t width, uint32_t height, bool postEffects) {
    render::Renderer r(context(), compiler(), scene);
    if (!postEffects) post::applyEffectList(r.postSettings(), "none");
    render::FrameRequest req;
    req.width = width;
    req.height = height;
    req.readHdr = true;
    req.readLdr = true;
    Rendered out;
    out.frame = r.render(req);
    out.view = viewMatrix(scene.camera.position, scene.camera.target);
    out.proj = perspectiveReversedZ(glm::radians(scene.camera.fov), float(width) / float(height), scene.camera.zNear, scene.camera.zFar);
    return out;
}

glm::vec3 hdrAt(const Image& img, int x, int y) {
    const float* p = &img.f32[(size_t(y) * img.width + x) * 4];
    return {p[0], p[1], p[2]};
}

glm::vec3 ldrAt(const Image& img, int x, int y) {
    const uint8_t* p = &img.u8[(size_t(y) * img.width + x) * 4];
    return glm::vec3(p[0], p[1], p[2]) / 255.0f;
}

Image renderEffects(Scene& scene, uint32_t width, uint32_t height, const std::string& effects, int frames,
                    const std::function<void(post::ChainSettings&)>& tweak, const std::function<void(int)>& beforeFrame) {
    render::Renderer r(context(), compiler(), scene);
    post::applyEffectList(r.postSettings(), effects);
    if (tweak) tweak(r.postSettings());
    render::FrameRequest req;
    req.width = width;
    req.height = height;
    render::FrameResult f;
    for (int i = 0; i < frames; ++i) {
        if (beforeFrame) beforeFrame(i);
        f = r.render(req);
    }
    return f.ldr;
}

double meanRgbError(const Image& a, const Image& b, const std::vector<bool>& mask) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t px = 0; px < size_t(a.width) * a.height; ++px) {
        if (!mask.empty() && !mask[px]) continue;
        for (size_t c = 0; c < 3; ++c) sum += std::abs(int(a.u8[px * 4 + c]) - int(b.u8[px * 4 + c]));
        ++n;
    }
    return n ? sum / double(3 * n) : 0.0;
}

TempDir::TempDir() {
    char tmpl[] = "/tmp/afterglow-test-XXXXXX";
    path = mkdtemp(tmpl);
}
TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
}

}  // namespace afterglow::test
