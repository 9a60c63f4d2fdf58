#include "app/viewer.h"

#include <SDL2/SDL.h>
#include <SDL2/SDL_vulkan.h>
#include <fmt/format.h>
#include <imgui.h>
#include <imgui_impl_sdl.h>
#include <imgui_impl_vulkan.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <deque>
#include <map>
#include <memory>

#include "app/camera_control.h"
#include "app/settings_ui.h"
#include "app/viewer_script.h"
#include "asset/camera_path.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "core/log.h"
#include "core/memory.h"
#include "gpu/shader.h"
#include "render/renderer.h"

namespace afterglow::view {

namespace {

// The swapchain and what depends on its images: views and framebuffers for the UI pass.
struct Swapchain {
    gpu::Context& ctx;
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_B8G8R8A8_UNORM;
    VkExtent2D extent{0, 0};
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    VkRenderPass uiPass = VK_NULL_HANDLE;
    VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;

    explicit Swapchain(gpu::Context& c) : ctx(c) {}
    Swapchain(const Swapchain&) = delete;  // owns Vulkan handles
    Swapchain& operator=(const Swapchain&) = delete;
    ~Swapchain() {
        destroyImages();
        if (handle) vkDestroySwapchainKHR(ctx.device(), handle, nullptr);
        if (uiPass) vkDestroyRenderPass(ctx.device(), uiPass, nullptr);
    }

    void destroyImages() {
        for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(ctx.device(), f, nullptr);
        for (VkImageView v : views) vkDestroyImageView(ctx.device(), v, nullptr);
        framebuffers.clear();
        views.clear();
    }

    void chooseFormat() {
        uint32_t n = 0;
        vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), ctx.surface(), &n, nullptr);
        std::vector<VkSurfaceFormatKHR> formats(n);
        vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), ctx.surface(), &n, formats.data());
        // Our display image is already sRGB-encoded: present it through a UNORM format.
        format = formats.empty() ? VK_FORMAT_B8G8R8A8_UNORM : formats[0].format;
        for (auto& f : formats)
            if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
                format = f.format;
                break;
            }
        VkAttachmentDescription a{};
        a.format = format;
        a.samples = VK_SAMPLE_COUNT_1_BIT;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the frame is already there; the UI goes on top
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        a.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        a.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sub{};
        sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sub.colorAttachmentCount = 1;
        sub.pColorAttachments = &ref;
        VkSubpassDependency dep{};
        dep.srcSubpass = VK_SUBPASS_EXTERNAL;
        dep.dstSubpass = 0;
        dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        rp.attachmentCount = 1;
        rp.pAttachments = &a;
        rp.subpassCount = 1;
        rp.pSubpasses = &sub;
        rp.dependencyCount = 1;
        rp.pDependencies = &dep;
        gpu::check(vkCreateRenderPass(ctx.device(), &rp, nullptr, &uiPass), "vkCreateRenderPass");
    }

    // false when the window has no area (minimised): nothing to present to.
    bool create(uint32_t w, uint32_t h, bool vsync) {
        vkDeviceWaitIdle(ctx.device());
        VkSurfaceCapabilitiesKHR caps;
        gpu::check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physicalDevice(), ctx.surface(), &caps), "surface capabilities");
        VkExtent2D e = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{w, h};
        e.width = std::clamp(e.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        e.height = std::clamp(e.height, caps.minImageExtent.height, caps.maxImageExtent.height);
        if (e.width == 0 || e.height == 0) return false;
        uint32_t n = 0;
        vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physicalDevice(), ctx.surface(), &n, nullptr);
        std::vector<VkPresentModeKHR> modes(n);
        vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physicalDevice(), ctx.surface(), &n, modes.data());
        mode = VK_PRESENT_MODE_FIFO_KHR;  // always available
        if (!vsync)
            for (VkPresentModeKHR m : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
                if (std::find(modes.begin(), modes.end(), m) != modes.end()) {
                    mode = m;
                    break;
                }
        VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
        ci.surface = ctx.surface();
        ci.minImageCount = std::max(caps.minImageCount, 2u);
        if (caps.maxImageCount) ci.minImageCount = std::min(ci.minImageCount + 1, caps.maxImageCount);
        ci.imageFormat = format;
        ci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
        ci.imageExtent = e;
        ci.imageArrayLayers = 1;
        ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ci.preTransform = caps.currentTransform;
        ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
        ci.presentMode = mode;
        ci.clipped = VK_TRUE;
        ci.oldSwapchain = handle;
        VkSwapchainKHR next = VK_NULL_HANDLE;
        gpu::check(vkCreateSwapchainKHR(ctx.device(), &ci, nullptr, &next), "vkCreateSwapchainKHR");
        destroyImages();
        if (handle) vkDestroySwapchainKHR(ctx.device(), handle, nullptr);
        handle = next;
        extent = e;
        uint32_t count = 0;
        vkGetSwapchainImagesKHR(ctx.device(), handle, &count, nullptr);
        images.resize(count);
        vkGetSwapchainImagesKHR(ctx.device(), handle, &count, images.data());
        for (VkImage img : images) {
            VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            vi.image = img;
            vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
            vi.format = format;
            vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            VkImageView v;
            gpu::check(vkCreateImageView(ctx.device(), &vi, nullptr, &v), "vkCreateImageView");
            views.push_back(v);
            VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
            fi.renderPass = uiPass;
            fi.attachmentCount = 1;
            fi.pAttachments = &v;
            fi.width = e.width;
            fi.height = e.height;
            fi.layers = 1;
            VkFramebuffer f;
            gpu::check(vkCreateFramebuffer(ctx.device(), &fi, nullptr, &f), "vkCreateFramebuffer");
            framebuffers.push_back(f);
        }
        return true;
    }
};

std::string timestampName() {
    std::time_t now = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&now));
    return buf;
}

struct SdlScope {
    SdlScope() {
        if (SDL_Init(SDL_INIT_VIDEO) != 0) throw Error("window", fmt::format("cannot start SDL video: {}", SDL_GetError()));
    }
    ~SdlScope() { SDL_Quit(); }
};

}  // namespace

int run(const Options& o) {
    std::vector<ScriptEvent> script = o.script.empty() ? std::vector<ScriptEvent>{} : loadScript(o.script);
    Scene scene = loadScene(o.scene, o.overrides);

    SdlScope sdl;
    SDL_Window* window = SDL_CreateWindow(fmt::format("afterglow — {}", scene.name).c_str(), SDL_WINDOWPOS_CENTERED,
                                          SDL_WINDOWPOS_CENTERED, o.width, o.height,
                                          SDL_WINDOW_VULKAN | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (!window) throw Error("window", fmt::format("cannot open a window: {}", SDL_GetError()));
    std::unique_ptr<SDL_Window, void (*)(SDL_Window*)> windowGuard(window, SDL_DestroyWindow);

    gpu::ContextOptions co = o.gpu;
    unsigned nExt = 0;
    SDL_Vulkan_GetInstanceExtensions(window, &nExt, nullptr);
    std::vector<const char*> ext(nExt);
    SDL_Vulkan_GetInstanceExtensions(window, &nExt, ext.data());
    for (const char* e : ext) co.instanceExtensions.push_back(e);
    co.createSurface = [window](VkInstance inst) {
        VkSurfaceKHR s = VK_NULL_HANDLE;
        if (!SDL_Vulkan_CreateSurface(window, inst, &s)) throw Error("window", fmt::format("cannot create a Vulkan surface: {}", SDL_GetError()));
        return s;
    };
    gpu::Context ctx(co);
    gpu::ShaderCompiler compiler(gpu::ShaderCompiler::defaultRoot(), gpu::ShaderCompiler::defaultCacheDir());

    Swapchain sc(ctx);
    sc.chooseFormat();
    int dw = 0, dh = 0;
    SDL_Vulkan_GetDrawableSize(window, &dw, &dh);
    bool haveSwapchain = sc.create(uint32_t(dw), uint32_t(dh), o.vsync);

    // Dear ImGui on its classic render pass (its 1.86 Vulkan back end has no dynamic rendering).
    VkDescriptorPool uiPool;
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 64};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pci.maxSets = 64;
    pci.poolSizeCount = 1;
    pci.pPoolSizes = &ps;
    gpu::check(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &uiPool), "vkCreateDescriptorPool");
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplSDL2_InitForVulkan(window);
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = ctx.instance();
    ii.PhysicalDevice = ctx.physicalDevice();
    ii.Device = ctx.device();
    ii.QueueFamily = ctx.queueFamily();
    ii.Queue = ctx.queue();
    ii.DescriptorPool = uiPool;
    ii.MinImageCount = 2;
    ii.ImageCount = uint32_t(std::max<size_t>(2, sc.images.size()));
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = [](VkResult r) {
        if (r != VK_SUCCESS) log::error("imgui vulkan: {}", gpu::resultName(r));
    };
    ImGui_ImplVulkan_Init(&ii, sc.uiPass);
    ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();

    VkFence acquireFence;
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    gpu::check(vkCreateFence(ctx.device(), &fci, nullptr, &acquireFence), "vkCreateFence");

    // Two renderers over one scene: A is what you see, B the right side of the split view.
    auto renderer = std::make_unique<render::Renderer>(ctx, compiler, scene);
    std::unique_ptr<render::Renderer> rendererB;
    post::ChainSettings settingsB = renderer->postSettings();
    bool split = false;
    std::string debugView;  // a graph resource shown instead of the image ("" = the image)
    float divider = 0.5f;
    CameraControl camera(scene.camera);
    CameraInput held;
    bool looking = false, quit = false, minimized = false, showUi = true;
    std::string pendingShot;  // path stem; "" = none
    std::string pendingWindowShot;  // the window as seen, UI included
    bool shotExr = false;
    std::deque<float> frameTimes;
    std::vector<graph::PassTiming> lastTimings;
    std::string status;
    size_t nextEvent = 0;
    CameraPath path;       // recorded keyframes (K adds one, P plays, "save path" writes JSON)
    bool playing = false;
    float playTime = 0.0f, recordTime = 0.0f;
    auto addKeyframe = [&] {
        path.keys.push_back({path.keys.empty() ? 0.0f : recordTime, camera.camera()});
        status = fmt::format("keyframe {} at {:.1f} s", path.keys.size(), path.keys.back().time);
    };
    // Saves `text` to `file` (atomically); the status line says whether it worked.
    auto saveText = [&](const std::string& file, const std::string& text) {
        try {
            writeFileAtomic(file, text);
            status = "saved " + file;
            return true;
        } catch (const Error& e) {
            status = e.what();
            log::error("{}", e.what());
            return false;
        }
    };
    auto savePath = [&](const std::string& file) {
        if (!saveText(file, cameraPathJson(path).dump(2) + "\n")) return;
        std::printf("camera path %s\n", file.c_str());
        std::fflush(stdout);
    };
    // The "memory" script event: host and device memory now, added to the samples kept in `file`
    // (rewritten whole each time), for the scripted resize soak.
    std::map<std::string, Json> memorySamples;
    auto sampleMemory = [&](const std::string& file, int frame) {
        Json& all = memorySamples[file];
        all.push_back({{"frame", frame}, {"heap_in_use_bytes", heapInUseBytes()}, {"host_rss_bytes", currentRssBytes()},
                       {"device_bytes", ctx.allocatedBytes()}});
        saveText(file, all.dump(1) + "\n");
    };
    gpu::ShaderWatcher watcher(compiler.root());
    auto lastWatch = std::chrono::steady_clock::now();
    bool reloadNow = false;
    auto reloadShaders = [&] {
        try {
            renderer->pipelines().reloadAll();
            if (rendererB) rendererB->pipelines().reloadAll();
            status = "shaders reloaded";
            std::printf("shaders reloaded\n");
        } catch (const Error& e) {
            // The last good pipelines keep running; the compiler's message goes to the panel.
            status = std::string("shader reload failed: ") + e.what();
            std::printf("shader reload failed: %s\n", e.what());
        }
        std::fflush(stdout);
    };
    auto last = std::chrono::steady_clock::now();
    int frame = 0, swapchainRebuilds = 0;
    int exitCode = 0;

    auto setKey = [&](const std::string& k, bool down) {
        if (k == "w") held.forward = down;
        else if (k == "s") held.back = down;
        else if (k == "a") held.left = down;
        else if (k == "d") held.right = down;
        else if (k == "q") held.down = down;
        else if (k == "e") held.up = down;
        else if (k == "shift") held.fast = down;
    };
    auto printCamera = [&] {
        Camera c = camera.camera();
        Json j = {{"camera", {{"position", {c.position.x, c.position.y, c.position.z}}, {"target", {c.target.x, c.target.y, c.target.z}},
                              {"fov", c.fov}, {"near", c.zNear}, {"far", c.zFar}}}};
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
    };
    auto rebuildIfRenderChanged = [&](const Json& before) {
        if (writeSettings(scene.render) == before) return;
        post::ChainSettings keep = renderer->postSettings();
        vkDeviceWaitIdle(ctx.device());
        rendererB.reset();
        renderer = std::make_unique<render::Renderer>(ctx, compiler, scene);
        renderer->postSettings() = keep;
    };

    while (!quit) {
        CameraInput in = held;
        SDL_Event ev;
        while (SDL_PollEvent(&ev)) {
            ImGui_ImplSDL2_ProcessEvent(&ev);
            bool uiWantsMouse = ImGui::GetIO().WantCaptureMouse && !looking, uiWantsKeys = ImGui::GetIO().WantCaptureKeyboard;
            switch (ev.type) {
                case SDL_QUIT: quit = true; break;
                case SDL_WINDOWEVENT:
                    if (ev.window.event == SDL_WINDOWEVENT_MINIMIZED) minimized = true;
                    if (ev.window.event == SDL_WINDOWEVENT_RESTORED || ev.window.event == SDL_WINDOWEVENT_SHOWN) minimized = false;
                    if (ev.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) haveSwapchain = false;  // recreate below
                    break;
                case SDL_MOUSEBUTTONDOWN:
                    if (ev.button.button == SDL_BUTTON_RIGHT && !uiWantsMouse) {
                        looking = !looking;
                        SDL_SetRelativeMouseMode(looking ? SDL_TRUE : SDL_FALSE);
                    }
                    break;
                case SDL_MOUSEMOTION:
                    if (looking || (camera.orbit() && (ev.motion.state & SDL_BUTTON_LMASK) && !uiWantsMouse))
                        in.mouse += glm::vec2(float(ev.motion.xrel), float(ev.motion.yrel));
                    if (split && (ev.motion.state & SDL_BUTTON_MMASK)) divider = std::clamp(float(ev.motion.x) / float(std::max(1, dw)), 0.0f, 1.0f);
                    break;
                case SDL_MOUSEWHEEL:
                    if (!uiWantsMouse) in.wheel += float(ev.wheel.y);
                    break;
                case SDL_KEYDOWN:
                case SDL_KEYUP: {
                    if (uiWantsKeys) break;
                    bool down = ev.type == SDL_KEYDOWN;
                    SDL_Keycode k = ev.key.keysym.sym;
                    if (k == SDLK_LSHIFT || k == SDLK_RSHIFT) setKey("shift", down);
                    else if (k >= SDLK_a && k <= SDLK_z) setKey(std::string(1, char('a' + (k - SDLK_a))), down);
                    if (down && !ev.key.repeat) {
                        if (k == SDLK_ESCAPE) quit = true;
                        if (k == SDLK_F12) { pendingShot = (std::filesystem::path(o.screenshotDir) / ("afterglow-" + timestampName())).string(); shotExr = true; }
                        if (k == SDLK_c) printCamera();
                        if (k == SDLK_f) camera.frame(scene.boundsMin(), scene.boundsMax());
                        if (k == SDLK_o) camera.setOrbit(!camera.orbit());
                        if (k == SDLK_TAB) showUi = !showUi;
                        if (k == SDLK_k) addKeyframe();
                        if (k == SDLK_p && path.keys.size() >= 2) { playing = !playing; playTime = 0.0f; }
                    }
                    break;
                }
                default: break;
            }
        }
        // Scripted events for this frame.
        while (nextEvent < script.size() && script[nextEvent].frame <= frame) {
            const ScriptEvent& e = script[nextEvent++];
            if (e.action == "key") setKey(e.text, e.down);
            else if (e.action == "mouse") in.mouse += e.xy;
            else if (e.action == "screenshot") { pendingShot = e.text; shotExr = false; }
            else if (e.action == "window_screenshot") pendingWindowShot = e.text;
            else if (e.action == "toggle") {
                post::ChainSettings& s = renderer->postSettings();
                s.setEnabled(e.text, !s.enabled(e.text));
            } else if (e.action == "set") {
                Json before = writeSettings(scene.render);
                Json doc = {{"render", before}, {"post", post::writeChainSettings(renderer->postSettings())}};
                applyOverride(doc, e.text, "post", {"render", "post"});
                readSettings(doc["render"], "render", o.script, scene.render);
                renderer->postSettings() = post::readChainSettings(doc["post"], o.script);
                rebuildIfRenderChanged(before);
            } else if (e.action == "resize") SDL_SetWindowSize(window, int(e.xy.x), int(e.xy.y));
            else if (e.action == "minimize") SDL_MinimizeWindow(window);
            else if (e.action == "restore") SDL_RestoreWindow(window);
            else if (e.action == "split") split = !split;
            else if (e.action == "print_camera") printCamera();
            else if (e.action == "reload_shaders") reloadNow = true;
            else if (e.action == "add_keyframe") addKeyframe();
            else if (e.action == "debug_view") debugView = e.text;
            else if (e.action == "play_path") { playing = path.keys.size() >= 2; playTime = 0.0f; }
            else if (e.action == "save_path") savePath(e.text);
            else if (e.action == "memory") sampleMemory(e.text, frame);
            else if (e.action == "quit") quit = true;
        }
        auto now = std::chrono::steady_clock::now();
        if (reloadNow || now - lastWatch > std::chrono::milliseconds(500)) {  // hot reload: edits apply within a second
            lastWatch = now;
            if (watcher.changed() || reloadNow) reloadShaders();
            reloadNow = false;
        }
        float dt = script.empty() ? std::chrono::duration<float>(now - last).count() : 1.0f / 60.0f;  // scripts: fixed steps
        last = now;
        camera.update(in, std::min(dt, 0.25f));
        recordTime += dt;
        ++frame;
        if (quit) break;

        if (minimized || (SDL_GetWindowFlags(window) & SDL_WINDOW_MINIMIZED)) {
            SDL_Delay(10);
            continue;
        }
        if (!haveSwapchain) {
            SDL_Vulkan_GetDrawableSize(window, &dw, &dh);
            haveSwapchain = dw > 0 && dh > 0 && sc.create(uint32_t(dw), uint32_t(dh), o.vsync);
            if (!haveSwapchain) { SDL_Delay(10); continue; }
            ++swapchainRebuilds;
        }

        // ---- UI
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplSDL2_NewFrame();
        ImGui::NewFrame();
        if (showUi) {
            ImGui::SetNextWindowPos({8, 8}, ImGuiCond_FirstUseEver);
            ImGui::SetNextWindowSize({360, 560}, ImGuiCond_FirstUseEver);
            ImGui::Begin("afterglow");
            ImGui::Text("%s  %ux%u", ctx.info().name.c_str(), sc.extent.width, sc.extent.height);
            float avg = 0;
            for (float t : frameTimes) avg += t;
            avg = frameTimes.empty() ? 0 : avg / float(frameTimes.size());
            ImGui::Text("frame %.2f ms (%.1f FPS)  %s", avg, avg > 0 ? 1000.0 / avg : 0.0, status.c_str());
            std::vector<float> ft(frameTimes.begin(), frameTimes.end());
            if (!ft.empty()) ImGui::PlotLines("frame ms", ft.data(), int(ft.size()), 0, nullptr, 0.0f, FLT_MAX, {0, 50});
            if (ImGui::CollapsingHeader("GPU time per pass", ImGuiTreeNodeFlags_DefaultOpen)) {
                std::vector<float> ms;
                for (auto& t : lastTimings) ms.push_back(float(t.ms));
                if (!ms.empty()) ImGui::PlotHistogram("##passes", ms.data(), int(ms.size()), 0, nullptr, 0.0f, FLT_MAX, {0, 60});
                for (auto& t : lastTimings) ImGui::Text("%-22s %8.3f ms", t.name.c_str(), t.ms);
            }
            if (ImGui::CollapsingHeader("Effects", ImGuiTreeNodeFlags_DefaultOpen)) {
                post::ChainSettings& s = renderer->postSettings();
                settingsUi("ssr", s.ssr);
                settingsUi("bloom", s.bloom);
                settingsUi("lens_flare", s.lensFlare);
                settingsUi("tonemap", s.tonemap);
                settingsUi("fxaa", s.fxaa);
                if (ImGui::Button("save settings")) {
                    std::string path = (std::filesystem::path(o.screenshotDir) / ("afterglow-post-" + timestampName() + ".json")).string();
                    saveText(path, Json{{"post", post::writeChainSettings(s)}}.dump(2) + "\n");
                }
            }
            if (ImGui::CollapsingHeader("Scene passes")) {
                Json before = writeSettings(scene.render);
                RenderSettings r = scene.render;
                if (settingsUi("render", r)) {
                    scene.render = r;
                    rebuildIfRenderChanged(before);
                }
                if (!scene.lights.empty()) ImGui::DragFloat("light 0 intensity", &scene.lights[0].intensity, 0.05f, 0.0f, 1e4f);
            }
            if (ImGui::CollapsingHeader("Debug view")) {
                if (ImGui::BeginCombo("resource", debugView.empty() ? "(final image)" : debugView.c_str())) {
                    if (ImGui::Selectable("(final image)", debugView.empty())) debugView.clear();
                    for (const std::string& n : renderer->viewableResources())
                        if (ImGui::Selectable(n.c_str(), n == debugView)) debugView = n;
                    ImGui::EndCombo();
                }
                std::vector<uint32_t> hist = renderer->luminanceHistogram();
                if (hist.empty()) {
                    ImGui::TextWrapped("luminance histogram: set tonemap.exposure_mode = auto");
                } else {
                    std::vector<float> hf(hist.begin(), hist.end());
                    const post::TonemapSettings& t = renderer->postSettings().tonemap;
                    ImGui::Text("luminance histogram, log2 from %.0f to %.0f EV", t.minEv, t.maxEv);
                    ImGui::PlotHistogram("##lum", hf.data(), int(hf.size()), 0, nullptr, 0.0f, FLT_MAX, {0, 60});
                }
            }
            if (ImGui::CollapsingHeader("A/B split")) {
                ImGui::Checkbox("split view (B on the right; middle mouse drags the divider)", &split);
                ImGui::SliderFloat("divider", &divider, 0.0f, 1.0f);
                if (split) {
                    settingsUi("B: bloom", settingsB.bloom);
                    settingsUi("B: ssr", settingsB.ssr);
                    settingsUi("B: lens_flare", settingsB.lensFlare);
                    settingsUi("B: tonemap", settingsB.tonemap);
                    settingsUi("B: fxaa", settingsB.fxaa);
                }
            }
            if (ImGui::CollapsingHeader("Camera path")) {
                ImGui::Text("%zu keyframes, %.1f s%s", path.keys.size(), path.duration(), playing ? " (playing)" : "");
                if (ImGui::Button("add keyframe (K)")) addKeyframe();
                ImGui::SameLine();
                if (ImGui::Button("play (P)") && path.keys.size() >= 2) { playing = true; playTime = 0.0f; }
                ImGui::SameLine();
                if (ImGui::Button("save path")) savePath((std::filesystem::path(o.screenshotDir) / ("afterglow-path-" + timestampName() + ".json")).string());
            }
            Camera c = camera.camera();
            ImGui::Text("camera (%.2f, %.2f, %.2f) speed %.2f %s", c.position.x, c.position.y, c.position.z, camera.speed,
                        camera.orbit() ? "orbit" : "free");
            ImGui::TextWrapped("RMB: look; WASD/QE move, Shift faster, wheel speed; O orbit, F frame; C print camera; K keyframe, P play path; F12 screenshot; Tab UI");
            ImGui::End();
        }
        ImGui::Render();

        // ---- render the frame(s)
        render::FrameRequest req;
        req.width = sc.extent.width;
        req.height = sc.extent.height;
        req.camera = camera.camera();
        if (playing) {
            playTime += dt;
            req.camera = path.at(playTime);
            if (playTime >= path.duration()) playing = false;
        }
        req.readLdr = true;
        req.readHdr = shotExr && !pendingShot.empty();
        req.debugView = debugView;
        auto t0 = std::chrono::steady_clock::now();
        render::FrameResult fa;
        render::FrameResult fb;
        try {
            fa = renderer->render(req);
            if (split) {
                if (!rendererB) rendererB = std::make_unique<render::Renderer>(ctx, compiler, scene);
                rendererB->postSettings() = settingsB;
                fb = rendererB->render(req);
            }
        } catch (const Error& e) {
            // A bad setting from the panel: keep running, say why.
            status = e.what();
            log::error("{}", e.what());
            ImGui::EndFrame();
            continue;
        }
        lastTimings = fa.timings;

        // ---- present: blit the display image(s), draw the UI on top
        uint32_t index = 0;
        VkResult acq = vkAcquireNextImageKHR(ctx.device(), sc.handle, UINT64_MAX, VK_NULL_HANDLE, acquireFence, &index);
        if (acq == VK_ERROR_OUT_OF_DATE_KHR) {
            haveSwapchain = false;
            continue;
        }
        if (acq != VK_SUBOPTIMAL_KHR) gpu::check(acq, "vkAcquireNextImageKHR");
        gpu::check(vkWaitForFences(ctx.device(), 1, &acquireFence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        vkResetFences(ctx.device(), 1, &acquireFence);
        gpu::Image* a = renderer->displayImage();
        gpu::Image* b = split && rendererB ? rendererB->displayImage() : nullptr;
        VkImage target = sc.images[index];
        std::unique_ptr<gpu::Buffer> windowPixels;
        if (!pendingWindowShot.empty())
            windowPixels = std::make_unique<gpu::Buffer>(ctx, size_t(sc.extent.width) * sc.extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        ctx.submitAndWait([&](VkCommandBuffer cmd) {
            gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
            auto blit = [&](gpu::Image* src, int32_t x0, int32_t x1) {
                if (!src || x1 <= x0) return;
                VkImageBlit r{};
                r.srcSubresource = r.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                r.srcOffsets[0] = r.dstOffsets[0] = {x0, 0, 0};
                r.srcOffsets[1] = r.dstOffsets[1] = {x1, int32_t(sc.extent.height), 1};
                vkCmdBlitImage(cmd, src->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r,
                               VK_FILTER_NEAREST);
            };
            int32_t w = int32_t(sc.extent.width), cut = b ? int32_t(divider * float(w)) : w;
            blit(a, 0, cut);
            blit(b, cut, w);
            gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
            VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
            rb.renderPass = sc.uiPass;
            rb.framebuffer = sc.framebuffers[index];
            rb.renderArea = {{0, 0}, sc.extent};
            vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
            ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
            vkCmdEndRenderPass(cmd);
            if (windowPixels) {
                gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
                VkBufferImageCopy c{};
                c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                c.imageExtent = {sc.extent.width, sc.extent.height, 1};
                vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, windowPixels->handle(), 1, &c);
                gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_NONE, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
            }
        });
        if (windowPixels) {
            Image img;
            img.width = int(sc.extent.width);
            img.height = int(sc.extent.height);
            img.u8.resize(size_t(img.width) * img.height * 4);
            std::memcpy(img.u8.data(), windowPixels->mapped(), img.u8.size());
            if (sc.format == VK_FORMAT_B8G8R8A8_UNORM)
                for (size_t i = 0; i < img.u8.size(); i += 4) std::swap(img.u8[i], img.u8[i + 2]);
            for (size_t i = 3; i < img.u8.size(); i += 4) img.u8[i] = 255;
            writePng(pendingWindowShot, img);
            std::printf("window screenshot %s\n", pendingWindowShot.c_str());
            std::fflush(stdout);
            pendingWindowShot.clear();
        }
        VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
        pi.swapchainCount = 1;
        pi.pSwapchains = &sc.handle;
        pi.pImageIndices = &index;
        VkResult pr = vkQueuePresentKHR(ctx.queue(), &pi);  // the frame's work has completed: nothing to wait for
        if (pr == VK_ERROR_OUT_OF_DATE_KHR || pr == VK_SUBOPTIMAL_KHR) haveSwapchain = false;
        else gpu::check(pr, "vkQueuePresentKHR");

        // Screenshots are the rendered frame, without the UI.
        if (!pendingShot.empty()) {
            std::string png = pendingShot.size() > 4 && pendingShot.substr(pendingShot.size() - 4) == ".png" ? pendingShot : pendingShot + ".png";
            writePng(png, fa.ldr);
            if (shotExr) writeExr(pendingShot + ".exr", fa.hdr);
            status = "saved " + png;
            std::printf("screenshot %s\n", png.c_str());
            std::fflush(stdout);
            pendingShot.clear();
        }
        frameTimes.push_back(std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (frameTimes.size() > 240) frameTimes.pop_front();
    }

    if (!frameTimes.empty()) {
        std::vector<float> sorted(frameTimes.begin(), frameTimes.end());
        std::sort(sorted.begin(), sorted.end());
        std::printf("%d frames at %ux%u on %s; frame time median %.1f ms over the last %zu; %d swapchain rebuilds\n", frame,
                    sc.extent.width, sc.extent.height, ctx.info().name.c_str(), sorted[sorted.size() / 2], sorted.size(),
                    swapchainRebuilds);
    }
    vkDeviceWaitIdle(ctx.device());
    rendererB.reset();
    renderer.reset();
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplSDL2_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(ctx.device(), uiPool, nullptr);
    vkDestroyFence(ctx.device(), acquireFence, nullptr);
    if (ctx.validationEnabled() && ctx.validationMessages() > 0) {
        std::fprintf(stderr, "error: validation: %u validation message(s); see the log above\n", ctx.validationMessages());
        exitCode = 3;
    }
    return exitCode;
}

}  // namespace afterglow::view
