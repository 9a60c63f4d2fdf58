// afterglow: one executable, subcommands per face (DESIGN.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/bench.h"
#include "app/commands.h"
#include "app/quality_presets.h"
#include "app/study.h"
#include "app/viewer.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/log.h"
#include "post/registry.h"

static bool strictInputs = false;
static std::string qualityPreset;  // --preset: its overrides go before the command's --set

// The options every scene-rendering subcommand shares.
static void addSharedOptions(CLI::App* cmd, std::string& camera, std::vector<std::string>& overrides, afterglow::gpu::ContextOptions& gpu) {
    cmd->add_option("--camera", camera, "the scene's camera, by name or index (default: the first)");
    cmd->add_flag("--strict", strictInputs, "treat every warning about an input (a texture not found) as an error");
    cmd->add_option("--set", overrides, "override a setting: path=value (e.g. render.aa=msaa, bloom.variant=gaussian)");
    cmd->add_option("--preset", qualityPreset, "quality preset low|medium|high|ultra (docs/quality-presets.md); --set refines it");
    cmd->add_flag("--validate", gpu.validate, "enable the Khronos validation layer; any message fails the run");
    cmd->add_option("--device", gpu.device, "pick the GPU whose name contains this");
}

static void addSceneOptions(CLI::App* cmd, std::string& scene, std::string& camera, std::vector<std::string>& overrides,
                            afterglow::gpu::ContextOptions& gpu) {
    cmd->add_option("scene", scene, "scene file (JSON) or built-in name (demo)")->required();
    addSharedOptions(cmd, camera, overrides, gpu);
}

// --width or --height alone keeps the default size's aspect (16:9 for 1280×720), rather than
// pairing the given side with the other's default.
static void keepAspect(const CLI::Option* w, const CLI::Option* h, int& width, int& height, int defaultW, int defaultH) {
    if (w->count() && !h->count()) height = std::max(1, int(std::lround(double(width) * defaultH / defaultW)));
    if (h->count() && !w->count()) width = std::max(1, int(std::lround(double(height) * defaultW / defaultH)));
}

// The error's line: settings the post chain validates after the scene loads (post.*) may
// still come from a --set, and then the message names it.
static std::string describe(const afterglow::Error& e, const std::string& scene, const std::vector<std::string>& overrides) {
    if (const auto* je = dynamic_cast<const afterglow::JsonError*>(&e)) try {
            afterglow::rethrowAsOverride(*je, scene, overrides);
        } catch (const afterglow::Error& fromSet) { return fromSet.what(); }
    return e.what();
}

namespace {
using namespace afterglow;

// Every subcommand's options, filled by the parser.
struct Commands {
    RenderOptions render;
    bench::Options bench;
    std::string resolutions = "1280x720,1920x1080";
    study::Options study;
    view::Options view;
    bool effectNamesOnly = false;
    CLI::App *renderCmd = nullptr, *benchCmd = nullptr, *studyCmd = nullptr, *viewCmd = nullptr, *devicesCmd = nullptr,
             *effectsCmd = nullptr, *mergeCmd = nullptr;
    std::vector<std::string> mergeDirs;  // study merge
    std::string mergeOutput;
    bool mergeHtml = true;
    // --width / --height of render, study and view, for keepAspect.
    struct Size {
        CLI::Option *w, *h;
        int *width, *height, defaultW, defaultH;
    };
    std::vector<Size> sizes;
};

std::string effectListHelp() { return fmt::format("post effects to run: all, none, or a list ({})", fmt::join(post::effectNames(), ",")); }

void addRender(CLI::App& app, Commands& c) {
    RenderOptions& ro = c.render;
    CLI::App* render = c.renderCmd = app.add_subcommand("render", "render a scene headless to PNG / EXR");
    addSceneOptions(render, ro.scene, ro.camera, ro.overrides, ro.gpu);
    render->add_option("-o,--output", ro.png, "image output, .png or .jpg (display-referred, tone mapped)");
    render->add_option("--exr", ro.exr, "EXR output (linear HDR)");
    CLI::Option* w =
        render->add_option("--width", ro.width, "output width in pixels (alone: height follows at 16:9)")->check(CLI::Range(1, 16384));
    CLI::Option* h =
        render->add_option("--height", ro.height, "output height in pixels (alone: width follows at 16:9)")->check(CLI::Range(1, 16384));
    c.sizes.push_back({w, h, &ro.width, &ro.height, RenderOptions{}.width, RenderOptions{}.height});
    render->add_option("--timings", ro.timings, "per-pass GPU timings as JSON");
    render->add_flag("--print-timings", ro.printTimings, "print per-pass GPU timings");
    render->add_option("--effects", ro.effects, effectListHelp());
    render->add_option("--camera-path", ro.cameraPath, "render this camera path (JSON keyframes) to --frames-dir");
    render->add_option("--frames-dir", ro.framesDir,
                       "write every frame here (frame_00000.png …): the camera path's, or --frames of the scene");
    render->add_option("--video", ro.video, "also encode the frames to this MP4 with ffmpeg");
    render->add_option("--shard", ro.shard, "with --frames-dir: write only the i-th (0..N-1) of N ranges of the frames: i/N");
    render->add_option("--debug-view", ro.debugView,
                       "output this graph resource instead (e.g. lighting.depth, lighting.normal, ssr.reflection, bloom.down2; a wrong "
                       "name lists the frame's)");
    render
        ->add_option("--ao-rays", ro.aoRays,
                     "light the ambient with Embree ray-traced ambient occlusion of this many rays per pixel at post.ao's radius, "
                     "instead of the screen-space AO (its ground truth)")
        ->check(CLI::Range(1, 65536));
    render
        ->add_option("--accumulate", ro.accumulate,
                     "write the ground truth of the camera effect that is on (dof or motion_blur): the mean in HDR of this many renders "
                     "without it, over the aperture or over the shutter centred on the last frame")
        ->check(CLI::Range(1, 65536));
    render->add_option("--graph", ro.graphDot, "write the render graph as Graphviz dot");
    render->add_option("--frames", ro.frames, "frames to render, 1/fps apart in the scene's time (the output and timings are the last's)")
        ->check(CLI::Range(1, 100000));
    render->add_option("--time", ro.time, "the scene's time at the first frame, in seconds (animations)")->check(CLI::Range(0.0, 1e6));
    render->add_option("--fps", ro.fps, "frames per second of scene time for --frames (a camera path has its own)")
        ->check(CLI::Range(1.0, 1000.0));
    render->add_option("--max-gpu-memory", ro.maxGpuMemoryMiB, "fail cleanly beyond this much device memory (MiB)");
}

void addBench(CLI::App& app, Commands& c) {
    bench::Options& bo = c.bench;
    CLI::App* cmd = c.benchCmd = app.add_subcommand("bench", "per-pass GPU time over resolutions, beside a measured bandwidth floor");
    addSceneOptions(cmd, bo.scene, bo.camera, bo.overrides, bo.gpu);
    cmd->add_option("--resolutions", c.resolutions, "comma-separated WIDTHxHEIGHT list");
    cmd->add_option("--frames", bo.frames, "measured frames per configuration")->check(CLI::Range(1, 100000));
    cmd->add_option("--warmup", bo.warmup, "discarded frames before measuring")->check(CLI::Range(0, 10000));
    cmd->add_option("--effects", bo.effects, effectListHelp());
    cmd->add_flag("!--no-variants", bo.variants, "skip the variant comparisons");
    cmd->add_flag("!--no-scaling", bo.scaling, "skip the triangle-count scaling");
    cmd->add_option("--dragon", bo.dragon, "the Stanford dragon PLY (tools/fetch-dragon.sh): scaling goes on to 10.5M triangles")
        ->check(CLI::ExistingFile);
    cmd->add_option("--orbit", bo.orbit, "turn the camera this many degrees a frame about its target (motion: motion blur, TAA)")
        ->check(CLI::Range(-30.0f, 30.0f));
    cmd->add_option("-o,--output", bo.output, "JSON report");
    cmd->add_option("--timing", bo.timing, "gpu (timestamps), serial (each pass alone, host-timed), auto (serial on CPU devices)")
        ->check(CLI::IsMember({"auto", "gpu", "serial"}));
}

void addStudy(CLI::App& app, Commands& c) {
    study::Options& so = c.study;
    CLI::App* cmd = c.studyCmd =
        app.add_subcommand("study", "what each effect changes (PSNR/SSIM/FLIP vs references) and costs, as an HTML report");
    // Not required here: `study merge DIR…` takes none (run() says when neither is given).
    cmd->add_option("scene", so.scenes, "scene files (JSON) or built-in names, studied in this order");
    addSharedOptions(cmd, so.camera, so.overrides, so.gpu);
    cmd->add_option("--shard", so.shard, "run only the i-th (0..N-1) of N slices of the work and write a partial result to -o: i/N");
    cmd->add_flag("--keep-going", so.keepGoing, "skip a scene that fails to load (the report names it) instead of stopping");
    cmd->add_flag("!--no-html", so.html, "write results.json and results.csv only (the page inlines every image: too big at 1080p)");
    c.mergeCmd = cmd->add_subcommand("merge", "assemble the report from the partial results of every --shard i/N");
    c.mergeCmd->add_option("shards", c.mergeDirs, "the shards' output folders")->required();
    c.mergeCmd->add_option("-o,--output", c.mergeOutput, "output folder (index.html, results.json, results.csv)")->required();
    c.mergeCmd->add_flag("!--no-html", c.mergeHtml, "write results.json and results.csv only, without reading the shards' images");
    cmd->add_option("-o,--output", so.output, "output folder (index.html, results.json, results.csv)");
    CLI::Option* w = cmd->add_option("--width", so.width, "image width")->check(CLI::Range(16, 8192));
    CLI::Option* h = cmd->add_option("--height", so.height, "image height")->check(CLI::Range(16, 8192));
    c.sizes.push_back({w, h, &so.width, &so.height, study::Options{}.width, study::Options{}.height});
    cmd->add_option("--cameras", so.cameras, "cameras: the scene's, then orbits about its target")->check(CLI::Range(1, 16));
    cmd->add_option("--temporal-frames", so.temporalFrames,
                    "frames of the temporal part (each anti-aliasing method along an orbit; 0 skips it)")
        ->check(CLI::Range(0, 240));
    cmd->add_option("--temporal-degrees", so.temporalDegreesPerFrame, "the temporal part's orbit speed, degrees a frame")
        ->check(CLI::Range(0.0f, 30.0f));
    cmd->add_option("--parts", so.parts,
                    "only these parts: effects (each effect, variant and anti-aliasing), reflections, ao, lens (depth of field, "
                    "motion blur), temporal; default all")
        ->delimiter(',')
        ->check(CLI::IsMember({"effects", "reflections", "ao", "lens", "temporal"}));
    cmd->add_option("--lens-samples", so.lensSamples,
                    "renders averaged for each reference of the camera part (depth of field, motion blur; 0 skips it)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--ppd", so.pixelsPerDegree, "FLIP viewing condition, pixels per degree")->check(CLI::Range(1.0, 1000.0));
}

void addView(CLI::App& app, Commands& c) {
    view::Options& vo = c.view;
    CLI::App* cmd = c.viewCmd = app.add_subcommand("view", "interactive viewer: free camera, live effect panel, GPU timings, A/B split");
    addSceneOptions(cmd, vo.scene, vo.camera, vo.overrides, vo.gpu);
    CLI::Option* w = cmd->add_option("--width", vo.width, "window width")->check(CLI::Range(64, 16384));
    CLI::Option* h = cmd->add_option("--height", vo.height, "window height")->check(CLI::Range(64, 16384));
    c.sizes.push_back({w, h, &vo.width, &vo.height, view::Options{}.width, view::Options{}.height});
    cmd->add_flag("!--no-vsync", vo.vsync, "present with mailbox/immediate instead of FIFO");
    cmd->add_option("--script", vo.script, "JSON file of events by frame (keys, mouse, screenshot, toggle, set, resize, quit)");
    cmd->add_option("--screenshot-dir", vo.screenshotDir, "where F12 screenshots go");
    cmd->add_option("--target-frame-ms", vo.targetFrameMs,
                    "dynamic resolution: hold this frame time by moving render.resolution_scale (turns TAA on)")
        ->check(CLI::Range(0.0f, 10000.0f));
}

std::string commandLine(int argc, char** argv) {
    std::string line = "afterglow";
    for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
    return line;
}

std::vector<std::string> splitCommas(const std::string& list) {
    std::vector<std::string> out;
    for (size_t a = 0, b; a <= list.size(); a = b + 1) {
        b = list.find(',', a);
        if (b == std::string::npos) b = list.size();
        if (b > a) out.push_back(list.substr(a, b - a));
    }
    return out;
}

int runCommand(Commands& c, int argc, char** argv) {
    if (*c.renderCmd) return runRender(c.render);
    if (*c.devicesCmd) return runDevices();
    if (*c.effectsCmd) return runEffects(c.effectNamesOnly);
    if (*c.viewCmd) return view::run(c.view);
    if (*c.mergeCmd) return study::runMerge(c.mergeDirs, c.mergeOutput, c.mergeHtml);
    if (*c.studyCmd) {
        c.study.commandLine = commandLine(argc, argv);
        return study::run(c.study);
    }
    c.bench.resolutions = splitCommas(c.resolutions);
    c.bench.commandLine = commandLine(argc, argv);
    return bench::run(c.bench);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"afterglow: a Vulkan renderer built around its post-processing pipeline"};
    app.require_subcommand(1);
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "log more");
    Commands c;
    addRender(app, c);
    addBench(app, c);
    addStudy(app, c);
    addView(app, c);
    c.devicesCmd = app.add_subcommand("devices", "list Vulkan devices");
    c.effectsCmd = app.add_subcommand("effects", "list the post effects: name, stage, variants, what each does");
    c.effectsCmd->add_flag("--names", c.effectNamesOnly, "only the names, space-separated, in the default order");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) { return app.exit(e); } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other error.
        std::fprintf(stderr, "error: %s\n", e.what());
        return e.get_exit_code() ? e.get_exit_code() : 2;
    }
    log::setVerbose(verbose);
    log::setStrict(strictInputs);
    for (const Commands::Size& s : c.sizes) keepAspect(s.w, s.h, *s.width, *s.height, s.defaultW, s.defaultH);
    // The scene and --set of a scene-rendering subcommand, for naming a --set in an error.
    const bool sceneCommand = *c.renderCmd || *c.viewCmd || *c.studyCmd || *c.benchCmd;
    const std::string studyScene = c.study.scenes.empty() ? "" : c.study.scenes.front();  // a --set error names the first
    const std::string& scene = *c.renderCmd ? c.render.scene : *c.viewCmd ? c.view.scene : *c.studyCmd ? studyScene : c.bench.scene;
    std::vector<std::string>& overrides = *c.renderCmd  ? c.render.overrides
                                          : *c.viewCmd  ? c.view.overrides
                                          : *c.studyCmd ? c.study.overrides
                                                        : c.bench.overrides;
    try {
        if (!qualityPreset.empty()) {
            const std::vector<std::string>& preset = app::presetOverrides(qualityPreset);
            overrides.insert(overrides.begin(), preset.begin(), preset.end());
        }
        return runCommand(c, argc, argv);
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", sceneCommand ? describe(e, scene, overrides).c_str() : e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
