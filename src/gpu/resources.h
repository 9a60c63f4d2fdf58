#pragma once
// RAII buffers, images and samplers. Each owns its Vulkan handles; images may instead be bound
// to memory owned elsewhere (the render graph's aliased transient memory).
#include <span>
#include <vector>

#include "gpu/context.h"

namespace afterglow::gpu {

class Buffer {
public:
    Buffer() = default;
    // hostVisible buffers are persistently mapped (staging, readback, per-frame constants).
    Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible);
    // A mapped buffer the host reads (a frame's readback): host-cached memory where the device has
    // coherent cached memory. The first host-visible type is often write-combined, which the CPU
    // reads at a fraction of its memory bandwidth.
    static Buffer hostRead(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage);
    ~Buffer();
    Buffer(Buffer&& o) noexcept { *this = std::move(o); }
    Buffer& operator=(Buffer&& o) noexcept;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return mapped_; }
    void write(const void* data, size_t bytes, size_t offset = 0);

private:
    Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, VkMemoryPropertyFlags preferred);
    void release();
    Context* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0, allocSize_ = 0;
    void* mapped_ = nullptr;
};

struct ImageDesc {
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    uint32_t width = 1, height = 1;
    uint32_t mips = 1;
    uint32_t layers = 1;  // 6 + cube = true for cube maps
    bool cube = false;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
};

bool isDepthFormat(VkFormat f);
uint32_t bytesPerPixel(VkFormat f);
uint32_t mipCount(uint32_t w, uint32_t h);

class Image {
public:
    Image() = default;
    // Allocates its own memory.
    Image(Context& ctx, const ImageDesc& desc);
    // Creates the image without memory; bind with bindMemory (used for aliasing).
    Image(Context& ctx, const ImageDesc& desc, bool deferMemory);
    ~Image();
    Image(Image&& o) noexcept { *this = std::move(o); }
    Image& operator=(Image&& o) noexcept;

    VkMemoryRequirements memoryRequirements() const;
    void bindMemory(VkDeviceMemory mem, VkDeviceSize offset);

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }  // all mips, all layers
    VkImageView mipView(uint32_t mip) const { return mipViews_.at(mip); }
    const ImageDesc& desc() const { return desc_; }
    VkImageAspectFlags aspect() const;

private:
    void createViews();
    void release();
    Context* ctx_ = nullptr;
    ImageDesc desc_;
    VkImage image_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;  // only when owned
    VkDeviceSize allocSize_ = 0;
    VkImageView view_ = VK_NULL_HANDLE;
    std::vector<VkImageView> mipViews_;
};

class Sampler {
public:
    Sampler() = default;
    Sampler(Context& ctx, const VkSamplerCreateInfo& ci);
    ~Sampler();
    Sampler(Sampler&& o) noexcept { *this = std::move(o); }
    Sampler& operator=(Sampler&& o) noexcept;
    VkSampler handle() const { return sampler_; }

private:
    void release();
    Context* ctx_ = nullptr;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

// The samplers every pass chooses from.
struct Samplers {
    // `anisotropy`: the material sampler's maximum (1 = trilinear only), capped by the device.
    explicit Samplers(Context& ctx, float anisotropy = 16.0f);
    Sampler linearRepeat;   // trilinear + anisotropic where supported: material textures
    Sampler linearClamp;    // full-screen inputs
    Sampler pointClamp;     // exact texel fetches
    Sampler shadowCompare;  // depth comparison (reversed Z) for PCF
    Sampler linearWrapU;    // equirect maps: wrap horizontally, clamp vertically
};

// One global memory barrier (synchronization2): buffers and everything else the graph does not track.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                   VkAccessFlags2 dstAccess);
// One image barrier (synchronization2), on a raw handle (swapchain images) or an Image.
void imageBarrier(VkCommandBuffer cmd, VkImage img, VkImageAspectFlags aspect, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess, VkImageLayout oldLayout, VkImageLayout newLayout,
                  uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS);
void imageBarrier(VkCommandBuffer cmd, const Image& img, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess, VkImageLayout oldLayout, VkImageLayout newLayout,
                  uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS);

// Uploads pixel data into mip 0 (layer by layer), generates the remaining mips by blits and
// leaves the image in READ_ONLY_OPTIMAL for sampling. `bytes` holds all layers of mip 0.
void uploadImage(Context& ctx, Image& img, std::span<const uint8_t> bytes);
// Device-local buffer filled through a staging buffer.
Buffer uploadBuffer(Context& ctx, std::span<const uint8_t> bytes, VkBufferUsageFlags usage);

}  // namespace afterglow::gpu
