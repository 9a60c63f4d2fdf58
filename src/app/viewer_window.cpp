#include "app/viewer_window.h"

#include <SDL2/SDL_vulkan.h>
#include <fmt/format.h>
#include <imgui.h>
#include <imgui_impl_sdl.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/log.h"

namespace afterglow::view {

// ------------------------------------------------------------------------------------ SDL, window
SdlScope::SdlScope() {
    if (SDL_Init(SDL_INIT_VIDEO) != 0) throw Error("window", fmt::format("cannot start SDL video: {}", SDL_GetError()));
}
SdlScope::~SdlScope() { SDL_Quit(); }

Window::Window(const std::string& title, int width, int height) {
    window_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width, height,
                               SDL_WINDOW_VULKAN | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (!window_) throw Error("window", fmt::format("cannot open a window: {}", SDL_GetError()));
}
Window::~Window() { SDL_DestroyWindow(window_); }

glm::ivec2 Window::drawableSize() const {
    int w = 0, h = 0;
    SDL_Vulkan_GetDrawableSize(window_, &w, &h);
    return {w, h};
}

glm::ivec2 Window::size() const {
    int w = 0, h = 0;
    SDL_GetWindowSize(window_, &w, &h);
    return {w, h};
}

float Window::dpiScale() const {
    glm::ivec2 s = size(), d = drawableSize();
    return s.x > 0 && d.x > 0 ? float(d.x) / float(s.x) : 1.0f;
}

gpu::ContextOptions Window::vulkanOptions(gpu::ContextOptions co) const {
    unsigned n = 0;
    SDL_Vulkan_GetInstanceExtensions(window_, &n, nullptr);
    std::vector<const char*> ext(n);
    SDL_Vulkan_GetInstanceExtensions(window_, &n, ext.data());
    for (const char* e : ext) co.instanceExtensions.push_back(e);
    SDL_Window* w = window_;
    co.createSurface = [w](VkInstance inst) {
        VkSurfaceKHR s = VK_NULL_HANDLE;
        if (!SDL_Vulkan_CreateSurface(w, inst, &s))
            throw Error("window", fmt::format("cannot create a Vulkan surface: {}", SDL_GetError()));
        return s;
    };
    return co;
}

// ------------------------------------------------------------------------------------- swapchain
Swapchain::Swapchain(gpu::Context& c) : ctx(c) {
    chooseFormat();
    createUiPass();
}

Swapchain::~Swapchain() {
    destroyImages();
    if (handle) vkDestroySwapchainKHR(ctx.device(), handle, nullptr);
    if (uiPass) vkDestroyRenderPass(ctx.device(), uiPass, nullptr);
}

void Swapchain::destroyImages() {
    for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(ctx.device(), f, nullptr);
    for (VkImageView v : views) vkDestroyImageView(ctx.device(), v, nullptr);
    framebuffers.clear();
    views.clear();
}

void Swapchain::chooseFormat() {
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
}

void Swapchain::createUiPass() {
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

VkPresentModeKHR Swapchain::chooseMode(bool vsync) const {
    if (vsync) return VK_PRESENT_MODE_FIFO_KHR;  // always available
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physicalDevice(), ctx.surface(), &n, nullptr);
    std::vector<VkPresentModeKHR> modes(n);
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physicalDevice(), ctx.surface(), &n, modes.data());
    for (VkPresentModeKHR m : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
        if (std::find(modes.begin(), modes.end(), m) != modes.end()) return m;
    return VK_PRESENT_MODE_FIFO_KHR;
}

bool Swapchain::create(uint32_t w, uint32_t h, bool vsync) {
    vkDeviceWaitIdle(ctx.device());
    VkSurfaceCapabilitiesKHR caps;
    gpu::check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physicalDevice(), ctx.surface(), &caps), "surface capabilities");
    VkExtent2D e = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{w, h};
    e.width = std::clamp(e.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    e.height = std::clamp(e.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (e.width == 0 || e.height == 0) return false;
    mode = chooseMode(vsync);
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

// -------------------------------------------------------------------------------------- UI layer
UiLayer::UiLayer(gpu::Context& ctx, const Window& window, const Swapchain& sc) : ctx_(ctx) {
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 64};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pci.maxSets = 64;
    pci.poolSizeCount = 1;
    pci.pPoolSizes = &ps;
    gpu::check(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &pool_), "vkCreateDescriptorPool");
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    sdl_ = ImGui_ImplSDL2_InitForVulkan(window.get());
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = ctx.instance();
    ii.PhysicalDevice = ctx.physicalDevice();
    ii.Device = ctx.device();
    ii.QueueFamily = ctx.queueFamily();
    ii.Queue = ctx.queue();
    ii.DescriptorPool = pool_;
    ii.MinImageCount = 2;
    ii.ImageCount = uint32_t(std::max<size_t>(2, sc.images.size()));
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = [](VkResult r) {
        if (r != VK_SUCCESS) log::error("imgui vulkan: {}", gpu::resultName(r));
    };
    vulkan_ = ImGui_ImplVulkan_Init(&ii, sc.uiPass);
    ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

UiLayer::~UiLayer() {
    vkDeviceWaitIdle(ctx_.device());
    if (vulkan_) ImGui_ImplVulkan_Shutdown();
    if (sdl_) ImGui_ImplSDL2_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
}

void UiLayer::newFrame() {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplSDL2_NewFrame();
    ImGui::NewFrame();
}

// ------------------------------------------------------------------------------------- presenter
Presenter::Presenter(gpu::Context& ctx) : ctx_(ctx) {
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    gpu::check(vkCreateFence(ctx.device(), &fci, nullptr, &acquired_), "vkCreateFence");
}

Presenter::~Presenter() {
    vkDeviceWaitIdle(ctx_.device());
    vkDestroyFence(ctx_.device(), acquired_, nullptr);
}

void Presenter::record(VkCommandBuffer cmd, Swapchain& sc, uint32_t index, const PresentInput& in, const gpu::Buffer* pixels) {
    VkImage target = sc.images[index];
    gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_BLIT_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    auto blit = [&](gpu::Image* src, int32_t x0, int32_t x1) {
        if (!src || x1 <= x0) return;
        VkImageBlit r{};
        r.srcSubresource = r.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        r.srcOffsets[0] = r.dstOffsets[0] = {x0, 0, 0};
        r.srcOffsets[1] = r.dstOffsets[1] = {x1, int32_t(sc.extent.height), 1};
        vkCmdBlitImage(cmd, src->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r,
                       VK_FILTER_NEAREST);
    };
    int32_t w = int32_t(sc.extent.width), cut = in.b ? int32_t(in.divider * float(w)) : w;
    blit(in.a, 0, cut);
    blit(in.b, cut, w);
    gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = sc.uiPass;
    rb.framebuffer = sc.framebuffers[index];
    rb.renderArea = {{0, 0}, sc.extent};
    vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
    if (!pixels) return;
    gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                      VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    VkBufferImageCopy c{};
    c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    c.imageExtent = {sc.extent.width, sc.extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pixels->handle(), 1, &c);
    gpu::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                      VK_PIPELINE_STAGE_2_NONE, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
}

// The swapchain image as RGBA8, alpha opaque, whatever the swapchain's channel order.
static Image windowImage(const Swapchain& sc, const gpu::Buffer& pixels) {
    Image img;
    img.width = int(sc.extent.width);
    img.height = int(sc.extent.height);
    img.u8.resize(size_t(img.width) * img.height * 4);
    std::memcpy(img.u8.data(), pixels.mapped(), img.u8.size());
    if (sc.format == VK_FORMAT_B8G8R8A8_UNORM)
        for (size_t i = 0; i < img.u8.size(); i += 4) std::swap(img.u8[i], img.u8[i + 2]);
    for (size_t i = 3; i < img.u8.size(); i += 4) img.u8[i] = 255;
    return img;
}

bool Presenter::present(Swapchain& sc, const PresentInput& in, Image* window) {
    uint32_t index = 0;
    VkResult acq = vkAcquireNextImageKHR(ctx_.device(), sc.handle, UINT64_MAX, VK_NULL_HANDLE, acquired_, &index);
    if (acq == VK_ERROR_OUT_OF_DATE_KHR) return false;
    if (acq != VK_SUBOPTIMAL_KHR) gpu::check(acq, "vkAcquireNextImageKHR");
    gpu::check(vkWaitForFences(ctx_.device(), 1, &acquired_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vkResetFences(ctx_.device(), 1, &acquired_);
    std::unique_ptr<gpu::Buffer> pixels;
    if (in.readWindow && window)
        pixels =
            std::make_unique<gpu::Buffer>(ctx_, size_t(sc.extent.width) * sc.extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    ctx_.submitAndWait([&](VkCommandBuffer cmd) { record(cmd, sc, index, in, pixels.get()); });
    if (pixels) *window = windowImage(sc, *pixels);
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc.handle;
    pi.pImageIndices = &index;
    VkResult pr = vkQueuePresentKHR(ctx_.queue(), &pi);  // the frame's work has completed: nothing to wait for
    if (pr == VK_ERROR_OUT_OF_DATE_KHR || pr == VK_SUBOPTIMAL_KHR) return false;
    gpu::check(pr, "vkQueuePresentKHR");
    return true;
}

}  // namespace afterglow::view
