// afterglow: one executable, subcommands per face (DESIGN.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "core/error.h"
#include "core/log.h"

int main(int argc, char** argv) {
    using namespace afterglow;
    CLI::App app{"afterglow: a Vulkan renderer built around its post-processing pipeline"};
    app.require_subcommand(1);
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "log more");

    RenderOptions ro;
    CLI::App* render = app.add_subcommand("render", "render a scene headless to PNG / EXR");
    render->add_option("scene", ro.scene, "scene file (JSON) or built-in name (demo)")->required();
    render->add_option("-o,--output", ro.png, "PNG output (display-referred, tone mapped)");
    render->add_option("--exr", ro.exr, "EXR output (linear HDR)");
    render->add_option("--width", ro.width, "output width in pixels")->check(CLI::Range(1, 16384));
    render->add_option("--height", ro.height, "output height in pixels")->check(CLI::Range(1, 16384));
    render->add_option("--timings", ro.timings, "per-pass GPU timings as JSON");
    render->add_flag("--print-timings", ro.printTimings, "print per-pass GPU timings");
    render->add_option("--set", ro.overrides, "override a setting: path=value (e.g. render.aa=msaa)");
    render->add_option("--effects", ro.effects, "post effects to run: all, none, or a list (ssr,bloom,lens_flare,tonemap,fxaa)");
    render->add_option("--graph", ro.graphDot, "write the render graph as Graphviz dot");
    render->add_option("--frames", ro.frames, "frames to render (timings are the last frame's)")->check(CLI::Range(1, 100000));
    render->add_flag("--validate", ro.gpu.validate, "enable the Khronos validation layer; any message fails the run");
    render->add_option("--device", ro.gpu.device, "pick the GPU whose name contains this");
    render->add_option("--max-gpu-memory", ro.maxGpuMemoryMiB, "fail cleanly beyond this much device memory (MiB)");

    CLI::App* devices = app.add_subcommand("devices", "list Vulkan devices");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other error.
        std::fprintf(stderr, "error: %s\n", e.what());
        return e.get_exit_code() ? e.get_exit_code() : 2;
    }
    log::setVerbose(verbose);
    try {
        if (*render) return runRender(ro);
        if (*devices) return runDevices();
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
