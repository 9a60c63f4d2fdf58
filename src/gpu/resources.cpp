#include "gpu/resources.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "core/error.h"

namespace afterglow::gpu {

// ---------------------------------------------------------------------------------------- Buffer
Buffer::Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible) : Buffer(ctx, size, usage, hostVisible, 0) {}

Buffer Buffer::hostRead(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage) {
    return Buffer(ctx, size, usage, true, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
}

Buffer::Buffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, VkMemoryPropertyFlags preferred)
    : ctx_(&ctx), size_(size) {
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = std::max<VkDeviceSize>(size, 16);
    ci.usage = usage;
    check(vkCreateBuffer(ctx.device(), &ci, nullptr, &buffer_), "vkCreateBuffer");
    ctx.countObjects(1);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
    try {
        memory_ = ctx.allocate(
            req,
            hostVisible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
            preferred);
    } catch (...) {
        vkDestroyBuffer(ctx.device(), buffer_, nullptr);
        ctx.countObjects(-1);
        buffer_ = VK_NULL_HANDLE;
        throw;
    }
    allocSize_ = req.size;
    check(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0), "vkBindBufferMemory");
    if (hostVisible) check(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        buffer_ = o.buffer_;
        memory_ = o.memory_;
        size_ = o.size_;
        allocSize_ = o.allocSize_;
        mapped_ = o.mapped_;
        o.buffer_ = VK_NULL_HANDLE;
        o.memory_ = VK_NULL_HANDLE;
        o.mapped_ = nullptr;
    }
    return *this;
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
    if (!ctx_) return;
    if (buffer_) {
        vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
        ctx_->countObjects(-1);
    }
    if (memory_) ctx_->free(memory_, allocSize_);
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
}

void Buffer::write(const void* data, size_t bytes, size_t offset) {
    if (!mapped_) throw Error("vulkan", "write to a buffer that is not host-visible");
    if (offset + bytes > size_) throw Error("vulkan", "buffer write out of range");
    std::memcpy(static_cast<char*>(mapped_) + offset, data, bytes);
}

// ----------------------------------------------------------------------------------------- Image
bool isDepthFormat(VkFormat f) {
    return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t bytesPerPixel(VkFormat f) {
    switch (f) {
        case VK_FORMAT_R8_UNORM:
            return 1;
        case VK_FORMAT_R16_SFLOAT:
        case VK_FORMAT_D16_UNORM:
            return 2;
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_B8G8R8A8_SRGB:
        case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
        case VK_FORMAT_R16G16_SNORM:
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
        case VK_FORMAT_R32_UINT:
            return 4;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R32G32_SFLOAT:
            return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            return 16;
        default:
            return 4;
    }
}

uint32_t mipCount(uint32_t w, uint32_t h) {
    uint32_t n = 1;
    while ((w | h) > 1) {
        w = std::max(1u, w / 2);
        h = std::max(1u, h / 2);
        ++n;
    }
    return n;
}

Image::Image(Context& ctx, const ImageDesc& desc) : Image(ctx, desc, true) {
    VkMemoryRequirements req = memoryRequirements();
    memory_ = ctx.allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    allocSize_ = req.size;
    bindMemory(memory_, 0);
}

Image::Image(Context& ctx, const ImageDesc& desc, bool) : ctx_(&ctx), desc_(desc) {
    if (desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384) throw Error("vulkan", "image size out of range");
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.flags = desc.cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = desc.format;
    ci.extent = {desc.width, desc.height, 1};
    ci.mipLevels = desc.mips;
    ci.arrayLayers = desc.layers;
    ci.samples = desc.samples;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = desc.usage;
    ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    check(vkCreateImage(ctx.device(), &ci, nullptr, &image_), "vkCreateImage");
    ctx.countObjects(1);
}

VkMemoryRequirements Image::memoryRequirements() const {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx_->device(), image_, &req);
    return req;
}

void Image::bindMemory(VkDeviceMemory mem, VkDeviceSize offset) {
    check(vkBindImageMemory(ctx_->device(), image_, mem, offset), "vkBindImageMemory");
    createViews();
}

VkImageAspectFlags Image::aspect() const { return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT; }

void Image::createViews() {
    // An image only copied to and from (a shadow map filled by a copy and only read back) has no
    // usage a view may have: it gets none.
    const VkImageUsageFlags viewable = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT;
    if (!(desc_.usage & viewable)) return;
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image_;
    vi.viewType = desc_.cube ? VK_IMAGE_VIEW_TYPE_CUBE : desc_.layers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
    vi.format = desc_.format;
    vi.subresourceRange = {aspect(), 0, desc_.mips, 0, desc_.layers};
    check(vkCreateImageView(ctx_->device(), &vi, nullptr, &view_), "vkCreateImageView");
    if (desc_.mips > 1)
        for (uint32_t m = 0; m < desc_.mips; ++m) {
            vi.subresourceRange = {aspect(), m, 1, 0, desc_.layers};
            VkImageView v;
            check(vkCreateImageView(ctx_->device(), &vi, nullptr, &v), "vkCreateImageView");
            mipViews_.push_back(v);
        }
    else mipViews_.push_back(view_);
}

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        desc_ = o.desc_;
        image_ = o.image_;
        memory_ = o.memory_;
        allocSize_ = o.allocSize_;
        view_ = o.view_;
        mipViews_ = std::move(o.mipViews_);
        o.image_ = VK_NULL_HANDLE;
        o.memory_ = VK_NULL_HANDLE;
        o.view_ = VK_NULL_HANDLE;
        o.mipViews_.clear();
    }
    return *this;
}

Image::~Image() { release(); }

void Image::release() {
    if (!ctx_) return;
    VkDevice d = ctx_->device();
    if (desc_.mips > 1)
        for (VkImageView v : mipViews_) vkDestroyImageView(d, v, nullptr);
    mipViews_.clear();
    if (view_) vkDestroyImageView(d, view_, nullptr);
    if (image_) {
        vkDestroyImage(d, image_, nullptr);
        ctx_->countObjects(-1);
    }
    if (memory_) ctx_->free(memory_, allocSize_);
    view_ = VK_NULL_HANDLE;
    image_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
}

// --------------------------------------------------------------------------------------- Sampler
Sampler::Sampler(Context& ctx, const VkSamplerCreateInfo& ci) : ctx_(&ctx) {
    check(vkCreateSampler(ctx.device(), &ci, nullptr, &sampler_), "vkCreateSampler");
    ctx.countObjects(1);
}
Sampler& Sampler::operator=(Sampler&& o) noexcept {
    if (this != &o) {
        release();
        ctx_ = o.ctx_;
        sampler_ = std::exchange(o.sampler_, VK_NULL_HANDLE);
    }
    return *this;
}
Sampler::~Sampler() { release(); }
void Sampler::release() {
    if (!ctx_ || !sampler_) return;
    vkDestroySampler(ctx_->device(), sampler_, nullptr);
    ctx_->countObjects(-1);
    sampler_ = VK_NULL_HANDLE;
}

static VkSamplerCreateInfo samplerInfo(VkFilter filter, VkSamplerAddressMode u, VkSamplerAddressMode v) {
    VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    ci.magFilter = ci.minFilter = filter;
    ci.mipmapMode = filter == VK_FILTER_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    ci.addressModeU = u;
    ci.addressModeV = ci.addressModeW = v;
    ci.maxLod = VK_LOD_CLAMP_NONE;
    return ci;
}

Samplers::Samplers(Context& ctx, float anisotropy) {
    auto rep = VK_SAMPLER_ADDRESS_MODE_REPEAT, clamp = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkSamplerCreateInfo ci = samplerInfo(VK_FILTER_LINEAR, rep, rep);
    float aniso = std::min(anisotropy, ctx.maxAnisotropy());
    if (aniso > 1.0f) {
        ci.anisotropyEnable = VK_TRUE;
        ci.maxAnisotropy = aniso;
    }
    linearRepeat = Sampler(ctx, ci);
    linearClamp = Sampler(ctx, samplerInfo(VK_FILTER_LINEAR, clamp, clamp));
    pointClamp = Sampler(ctx, samplerInfo(VK_FILTER_NEAREST, clamp, clamp));
    linearWrapU = Sampler(ctx, samplerInfo(VK_FILTER_LINEAR, rep, clamp));
    VkSamplerCreateInfo sc = samplerInfo(VK_FILTER_LINEAR, clamp, clamp);
    sc.addressModeU = sc.addressModeV = sc.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    sc.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;  // reversed Z: outside the map = far = lit
    sc.compareEnable = VK_TRUE;
    sc.compareOp = VK_COMPARE_OP_GREATER_OR_EQUAL;
    sc.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sc.maxLod = 0.0f;
    shadowCompare = Sampler(ctx, sc);
}

// -------------------------------------------------------------------------------------- transfers
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                   VkAccessFlags2 dstAccess) {
    VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    mb.srcStageMask = srcStage;
    mb.srcAccessMask = srcAccess;
    mb.dstStageMask = dstStage;
    mb.dstAccessMask = dstAccess;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &mb;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void imageBarrier(VkCommandBuffer cmd, VkImage img, VkImageAspectFlags aspect, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess, VkImageLayout oldLayout, VkImageLayout newLayout,
                  uint32_t baseMip, uint32_t mipCount) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = srcStage;
    b.srcAccessMask = srcAccess;
    b.dstStageMask = dstStage;
    b.dstAccessMask = dstAccess;
    b.oldLayout = oldLayout;
    b.newLayout = newLayout;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = img;
    b.subresourceRange = {aspect, baseMip, mipCount, 0, VK_REMAINING_ARRAY_LAYERS};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void imageBarrier(VkCommandBuffer cmd, const Image& img, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess, VkImageLayout oldLayout, VkImageLayout newLayout,
                  uint32_t baseMip, uint32_t mipCount) {
    imageBarrier(cmd, img.handle(), img.aspect(), srcStage, srcAccess, dstStage, dstAccess, oldLayout, newLayout, baseMip, mipCount);
}

void uploadImage(Context& ctx, Image& img, std::span<const uint8_t> bytes) {
    const ImageDesc& d = img.desc();
    Buffer staging(ctx, bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    staging.write(bytes.data(), bytes.size());
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {img.aspect(), 0, 0, d.layers};
        copy.imageExtent = {d.width, d.height, 1};
        vkCmdCopyBufferToImage(cmd, staging.handle(), img.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        int32_t w = int32_t(d.width), h = int32_t(d.height);
        for (uint32_t m = 1; m < d.mips; ++m) {
            imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                         VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, m - 1,
                         1);
            VkImageBlit blit{};
            blit.srcSubresource = {img.aspect(), m - 1, 0, d.layers};
            blit.srcOffsets[1] = {w, h, 1};
            w = std::max(1, w / 2);
            h = std::max(1, h / 2);
            blit.dstSubresource = {img.aspect(), m, 0, d.layers};
            blit.dstOffsets[1] = {w, h, 1};
            vkCmdBlitImage(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &blit, VK_FILTER_LINEAR);
            imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_BLIT_BIT, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL, m - 1, 1);
        }
        imageBarrier(cmd, img, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                     VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL,
                     d.mips - 1, 1);
    });
}

Buffer uploadBuffer(Context& ctx, std::span<const uint8_t> bytes, VkBufferUsageFlags usage) {
    Buffer dst(ctx, bytes.size(), usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    Buffer staging(ctx, bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    staging.write(bytes.data(), bytes.size());
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, 0, bytes.size()};
        vkCmdCopyBuffer(cmd, staging.handle(), dst.handle(), 1, &c);
    });
    return dst;
}

}  // namespace afterglow::gpu
