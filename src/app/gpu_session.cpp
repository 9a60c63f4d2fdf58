#include "app/gpu_session.h"

#include <fmt/format.h>

#include <cstdlib>

#include "core/error.h"
#include "post/chain.h"

namespace afterglow::app {

static gpu::ContextOptions withEnvironment(gpu::ContextOptions o) {
    if (const char* v = std::getenv("AFTERGLOW_VALIDATE"); v && std::string(v) == "1") o.validate = true;
    return o;
}

GpuSession::GpuSession(gpu::ContextOptions options)
    : ctx(withEnvironment(std::move(options))), compiler(gpu::ShaderCompiler::defaultRoot(), gpu::ShaderCompiler::defaultCacheDir()) {}

std::unique_ptr<render::Renderer> GpuSession::renderer(const Scene& scene, const std::string& effects) {
    auto r = std::make_unique<render::Renderer>(ctx, compiler, scene);
    if (!effects.empty()) post::applyEffectList(r->postSettings(), effects);
    return r;
}

uint32_t GpuSession::validationMessages() const { return ctx.validationEnabled() ? ctx.validationMessages() : 0; }

void GpuSession::checkValidation() const {
    if (uint32_t n = validationMessages(); n > 0) throw Error("validation", fmt::format("{} validation message(s); see the log above", n));
}

}  // namespace afterglow::app
