#pragma once
// The Vulkan instance, the chosen physical device, the logical device with one queue that does
// graphics, compute and transfer, and what the rest of the program needs from them.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gpu/vk.h"

namespace afterglow::gpu {

struct ContextOptions {
    bool validate = false;         // Khronos validation layer; every message is counted
    std::string device;            // substring of the device name to pick; empty = prefer discrete
    uint64_t maxDeviceMemory = 0;  // 0 = no budget; else allocations beyond it fail cleanly
    // For a window: instance extensions the surface needs, and a function creating the surface
    // once the instance exists. The device then has VK_KHR_swapchain and a queue that presents.
    std::vector<std::string> instanceExtensions;
    std::function<VkSurfaceKHR(VkInstance)> createSurface;
};

struct DeviceInfo {
    std::string name;
    std::string driver;
    std::string type;  // discrete, integrated, cpu, ...
    uint32_t apiVersion = 0;
    VkDriverId driverId = VkDriverId(0);  // which driver, as a number: conventions that differ by driver
};

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return phys_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    VkSurfaceKHR surface() const { return surface_; }
    uint32_t queueFamily() const { return queueFamily_; }
    const VkPhysicalDeviceProperties& properties() const { return props_; }
    const DeviceInfo& info() const { return info_; }
    float timestampPeriodNs() const { return props_.limits.timestampPeriod; }
    bool timestampsSupported() const { return timestamps_; }
    float maxAnisotropy() const { return anisotropy_ ? props_.limits.maxSamplerAnisotropy : 1.0f; }
    // 64-bit integers in shaders and 64-bit atomics on storage buffers (the compute rasterizer's
    // depth+id atomicMax), enabled where the device has them.
    bool shaderInt64() const { return int64_; }
    bool bufferInt64Atomics() const { return int64Atomics_; }
    // The geometryShader feature, enabled where present: a fragment shader reading its primitive's
    // index (SV_PrimitiveID, the visibility pass's triangle id) declares the Geometry capability.
    bool geometryShader() const { return geometryShader_; }

    // Validation messages (warnings and errors) seen since start.
    uint32_t validationMessages() const { return validationMessages_.load(); }
    bool validationEnabled() const { return validate_; }

    // A memory type with `props`, one that also has `preferred` where the device offers one.
    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags props, VkMemoryPropertyFlags preferred = 0) const;
    // All device memory goes through here, so it is counted and can be budgeted.
    VkDeviceMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags props, VkMemoryPropertyFlags preferred = 0);
    void free(VkDeviceMemory mem, VkDeviceSize size);
    uint64_t allocatedBytes() const { return allocated_; }
    uint64_t peakAllocatedBytes() const { return peak_; }
    // Live buffers, images, samplers and pipelines of the RAII wrappers (gpu/resources.h,
    // gpu/pipeline.h): a leak check that nothing else on the machine can move.
    void countObjects(int64_t delta) { liveObjects_ += delta; }
    int64_t liveObjects() const { return liveObjects_.load(); }

    // Records commands into a fresh command buffer, submits and waits (timeline semaphore).
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record);

    PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;

    static std::vector<DeviceInfo> listDevices();

private:
    // The constructor's steps. A constructor that throws runs no destructor: it calls release().
    void setUpInstance(const ContextOptions& options);
    void pickPhysicalDevice(const ContextOptions& options);
    void pickQueueFamily();
    void createDevice();
    void release();
    static VkBool32 VKAPI_PTR debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                            const VkDebugUtilsMessengerCallbackDataEXT*, void*);
    VkInstance instance_ = VK_NULL_HANDLE;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice phys_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    VkPhysicalDeviceProperties props_{};
    VkPhysicalDeviceMemoryProperties memProps_{};
    DeviceInfo info_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkSemaphore timeline_ = VK_NULL_HANDLE;
    uint64_t timelineValue_ = 0;
    bool validate_ = false, anisotropy_ = false, timestamps_ = false, int64_ = false, int64Atomics_ = false, geometryShader_ = false;
    uint64_t budget_ = 0, allocated_ = 0, peak_ = 0;
    std::atomic<uint32_t> validationMessages_{0};
    std::atomic<int64_t> liveObjects_{0};
};

}  // namespace afterglow::gpu
