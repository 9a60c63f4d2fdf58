#pragma once
// The viewer's window side, each piece RAII so nothing leaks when start-up or a frame throws:
// SDL itself, the window, its Vulkan swapchain (with the classic render pass and framebuffers
// that Dear ImGui 1.86's Vulkan back end needs), the UI layer, and the presenter that puts the
// rendered frame(s), a divider and the UI on a swapchain image.
#include <SDL2/SDL.h>

#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "asset/image.h"
#include "gpu/context.h"
#include "gpu/resources.h"

namespace afterglow::view {

struct SdlScope {
    SdlScope();
    ~SdlScope();
    SdlScope(const SdlScope&) = delete;
    SdlScope& operator=(const SdlScope&) = delete;
};

class Window {
public:
    Window(const std::string& title, int width, int height);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
    SDL_Window* get() const { return window_; }
    glm::ivec2 drawableSize() const;  // pixels
    glm::ivec2 size() const;          // window points
    float dpiScale() const;           // pixels per point (1 without HiDPI)
    // `base` plus the instance extensions and the surface this window needs.
    gpu::ContextOptions vulkanOptions(gpu::ContextOptions base) const;

private:
    SDL_Window* window_ = nullptr;
};

struct Swapchain {
    explicit Swapchain(gpu::Context& c);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;  // owns Vulkan handles
    Swapchain& operator=(const Swapchain&) = delete;
    // false when the window has no area (minimised): nothing to present to.
    bool create(uint32_t w, uint32_t h, bool vsync);

    gpu::Context& ctx;
    VkSwapchainKHR handle = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_B8G8R8A8_UNORM;
    VkExtent2D extent{0, 0};
    std::vector<VkImage> images;
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    VkRenderPass uiPass = VK_NULL_HANDLE;
    VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;

private:
    void chooseFormat();
    void createUiPass();
    void destroyImages();
    VkPresentModeKHR chooseMode(bool vsync) const;
};

// Dear ImGui: its context, descriptor pool and SDL2 + Vulkan back ends.
class UiLayer {
public:
    UiLayer(gpu::Context& ctx, const Window& window, const Swapchain& sc);
    ~UiLayer();
    UiLayer(const UiLayer&) = delete;
    UiLayer& operator=(const UiLayer&) = delete;
    void newFrame();

private:
    gpu::Context& ctx_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    bool sdl_ = false, vulkan_ = false;
};

// One presented frame: `a` left of `cut` (pixels), `b` (if any) right of it, the UI on top.
struct PresentInput {
    gpu::Image* a = nullptr;
    gpu::Image* b = nullptr;
    float divider = 0.5f;     // fraction of the width where b starts
    bool readWindow = false;  // also read the window as shown back into `window`
};

class Presenter {
public:
    explicit Presenter(gpu::Context& ctx);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;
    // false: the swapchain is out of date (rebuild it, then try the next frame).
    bool present(Swapchain& sc, const PresentInput& in, Image* window);

private:
    void record(VkCommandBuffer cmd, Swapchain& sc, uint32_t index, const PresentInput& in, const gpu::Buffer* pixels);
    gpu::Context& ctx_;
    VkFence acquired_ = VK_NULL_HANDLE;
};

}  // namespace afterglow::view
