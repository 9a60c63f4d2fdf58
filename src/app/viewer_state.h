#pragma once
// What the viewer knows between frames, shared by its input handling (viewer_input.cpp), its
// panel (viewer_panel.cpp) and its frame loop (viewer.cpp).
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "app/camera_control.h"
#include "app/dynamic_resolution.h"
#include "app/path_recorder.h"
#include "app/viewer.h"
#include "core/memory.h"
#include "core/settings.h"
#include "gpu/shader.h"
#include "render/renderer.h"

namespace afterglow::view {

// The "memory" script event's samples, kept in a vector reserved up front, so that taking a
// sample does not itself grow what afterglow holds (the resize soak test judges that).
struct MemorySample {
    int frame = 0;
    uint64_t heapInUse = 0, rss = 0, device = 0;
    OwnedHeap owned;
    int64_t gpuObjects = 0;
};

struct FrameStats {
    std::deque<float> frameMs;              // the last 240 frames, wall time
    std::vector<graph::PassTiming> passes;  // the last frame's
    bool serial = false;                    // passes timed one by one on the host (CPU devices)
    double renderMs = 0.0;                  // the last frame's render call, wall time
    double passTotalMs() const;
    double medianFrameMs() const;
};

struct ViewerState {
    ViewerState(const Options& o, Scene& scene, gpu::Context& ctx, gpu::ShaderCompiler& compiler);

    const Options& options;
    Scene& scene;
    gpu::Context& ctx;
    gpu::ShaderCompiler& compiler;
    std::unique_ptr<render::Renderer> renderer, rendererB;  // A is what you see, B the split's right side
    post::ChainSettings settingsB;
    bool split = false;
    float divider = 0.5f;
    std::string debugView;       // a graph resource shown instead of the image ("" = the image)
    float debugExposure = 0.0f;  // EV applied to HDR debug views before display
    CameraControl camera;
    CameraInput held;
    bool looking = false, quit = false, minimized = false, showUi = true, reloadNow = false;
    int reloads = 0;          // shader reloads tried (applied or failed), for a script's wait_reloads
    std::string pendingShot;  // path stem of the next screenshot; "" = none
    bool shotExr = false;
    std::string pendingWindowShot;  // the window as seen, UI included
    PathRecorder recorder;
    bool playing = false;
    float playTime = 0.0f;
    float sceneTime = 0.0f;  // the scene's animations run in real time while `animating`
    bool animating = true;
    double clock = 0.0;  // seconds of viewer time (scripts: 1/60 per frame)
    std::string status;
    FrameStats stats;
    DynamicResolution dynamicResolution;
    std::vector<MemorySample> memory;
    int frame = 0, swapchainRebuilds = 0;

    void setSplit(bool on);  // B starts from A's current settings
    // Dynamic resolution on (ms > 0: TAA turned on, the scale moves from the scene's) or off.
    void setTargetFrameMs(float ms);
    // After each frame: the scale dynamic resolution wants, applied to the scene.
    void holdFrameTime(float frameMs);
    void addKeyframe();
    void play();
    // Rebuilds the renderers when the scene passes' settings differ from `before` (post settings kept).
    void rebuildIfRenderChanged(const Json& before);
    void applySetting(const std::string& assignment, const std::string& source);  // "path=value"
    // Click to focus: depth of field's autofocus on the point at `uv` of the image (A's chain).
    void focusAt(glm::vec2 uv);
    // Several at once, one renderer rebuild (a quality preset: app/quality_presets.h).
    void applySettings(const std::vector<std::string>& assignments, const std::string& source);
    void reloadShaders();
    bool saveText(const std::string& file, const std::string& text);  // the status line says how it went
    void savePath(const std::string& file);
    void sampleMemory(const std::string& file);
    void printCamera() const;
    void printTimings() const;
};

// A name for files saved from the viewer: local time, YYYYMMDD-HHMMSS.
std::string timestampName();

}  // namespace afterglow::view
