#pragma once
// What every driver (render, bench, study, view) sets up before it renders and checks after:
// the Vulkan context, the shader compiler with its disk cache, renderers with an --effects list
// applied, and the validation layer's verdict.
#include <memory>
#include <string>

#include "gpu/context.h"
#include "gpu/shader.h"
#include "render/renderer.h"

namespace afterglow::app {

class GpuSession {
public:
    // AFTERGLOW_VALIDATE=1 in the environment turns the validation layer on, as --validate does.
    explicit GpuSession(gpu::ContextOptions options);

    gpu::Context ctx;
    gpu::ShaderCompiler compiler;

    // A renderer of `scene` whose post chain runs the --effects list `effects` ("" = as the
    // scene says).
    std::unique_ptr<render::Renderer> renderer(const Scene& scene, const std::string& effects = "");
    // The validation layer's messages so far (0 when it is off).
    uint32_t validationMessages() const;
    // Throws Error("validation", "N validation message(s); see the log above") if there were any.
    void checkValidation() const;
};

}  // namespace afterglow::app
