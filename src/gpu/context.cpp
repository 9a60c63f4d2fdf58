#include "gpu/context.h"

#include <fmt/format.h>

#include "core/sanitizer.h"
#if AFTERGLOW_ASAN
#include <dlfcn.h>
#include <link.h>
#endif

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/log.h"

namespace afterglow::gpu {

const char* resultName(VkResult r) {
    switch (r) {
        case VK_SUCCESS:
            return "VK_SUCCESS";
        case VK_NOT_READY:
            return "VK_NOT_READY";
        case VK_TIMEOUT:
            return "VK_TIMEOUT";
        case VK_ERROR_OUT_OF_HOST_MEMORY:
            return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY:
            return "VK_ERROR_OUT_OF_DEVICE_MEMORY (out of GPU memory)";
        case VK_ERROR_INITIALIZATION_FAILED:
            return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST:
            return "VK_ERROR_DEVICE_LOST (the GPU stopped responding)";
        case VK_ERROR_LAYER_NOT_PRESENT:
            return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT:
            return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT:
            return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER:
            return "VK_ERROR_INCOMPATIBLE_DRIVER (no Vulkan driver found)";
        case VK_ERROR_FORMAT_NOT_SUPPORTED:
            return "VK_ERROR_FORMAT_NOT_SUPPORTED";
        case VK_ERROR_OUT_OF_DATE_KHR:
            return "VK_ERROR_OUT_OF_DATE_KHR";
        default:
            return "VkResult error";
    }
}

void check(VkResult r, const char* what) {
    if (r != VK_SUCCESS) throw Error("vulkan", fmt::format("{}: {} ({})", what, resultName(r), int(r)));
}

VkBool32 VKAPI_PTR Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Context*>(user);
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        self->validationMessages_++;
        log::error("validation: {}", data->pMessage);
    }
    return VK_FALSE;
}

static const char* deviceTypeName(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        default:
            return "other";
    }
}

static VkInstance createInstance(bool validate, bool* haveDebugUtils, const std::vector<std::string>& extra = {}) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "afterglow";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> layers, exts;
    *haveDebugUtils = false;
    if (validate) {
        uint32_t n = 0;
        vkEnumerateInstanceLayerProperties(&n, nullptr);
        std::vector<VkLayerProperties> props(n);
        vkEnumerateInstanceLayerProperties(&n, props.data());
        bool found =
            std::any_of(props.begin(), props.end(), [](auto& p) { return std::strcmp(p.layerName, "VK_LAYER_KHRONOS_validation") == 0; });
        if (!found) throw Error("vulkan", "--validate: the Khronos validation layer is not installed (Debian: vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        *haveDebugUtils = true;
    }
    for (const std::string& e : extra) exts.push_back(e.c_str());
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    VkInstance inst = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &inst);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
        throw Error("vulkan", "no Vulkan 1.3 driver found (install mesa-vulkan-drivers, or check VK_DRIVER_FILES)");
    check(r, "vkCreateInstance");
    return inst;
}

static std::vector<VkPhysicalDevice> physicalDevices(VkInstance inst) {
    uint32_t n = 0;
    check(vkEnumeratePhysicalDevices(inst, &n, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devs(n);
    check(vkEnumeratePhysicalDevices(inst, &n, devs.data()), "vkEnumeratePhysicalDevices");
    return devs;
}

static DeviceInfo describe(VkPhysicalDevice d) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &driver;
    vkGetPhysicalDeviceProperties2(d, &p2);
    DeviceInfo info;
    info.name = p2.properties.deviceName;
    info.driver = fmt::format("{} {}", driver.driverName, driver.driverInfo);
    info.type = deviceTypeName(p2.properties.deviceType);
    info.apiVersion = p2.properties.apiVersion;
    info.driverId = driver.driverID;
    return info;
}

namespace {
// LeakSanitizer reports leaks at exit, after the Vulkan loader has dlclose()d its drivers and
// layers; their frames then read "<unknown module>" and tools/lsan.supp cannot match them. In
// sanitizer builds every library loaded so far is pinned (RTLD_NODELETE) once the drivers are
// loaded (the device made, or no device matched, or the devices listed), so each leak is named by
// the library that made it.
void pinLoadedLibrariesForLeakReports() {
#if AFTERGLOW_ASAN
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void*) {
            if (info->dlpi_name && info->dlpi_name[0]) dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
#endif
}
}  // namespace

std::vector<DeviceInfo> Context::listDevices() {
    bool dbg;
    VkInstance inst = createInstance(false, &dbg);
    std::vector<DeviceInfo> out;
    for (VkPhysicalDevice d : physicalDevices(inst)) out.push_back(describe(d));
    pinLoadedLibrariesForLeakReports();
    vkDestroyInstance(inst, nullptr);
    return out;
}

Context::Context(const ContextOptions& options) : validate_(options.validate), budget_(options.maxDeviceMemory) {
    try {
        setUpInstance(options);
        pickPhysicalDevice(options);
        pickQueueFamily();
        createDevice();
    } catch (...) {
        // The error path too ("no device matches …"): the driver enumeration loaded leaks at exit
        // as much as a device does, and once it was reported from <unknown module>.
        pinLoadedLibrariesForLeakReports();
        release();  // no destructor runs for a constructor that throws: the instance would leak
        throw;
    }
    pinLoadedLibrariesForLeakReports();
    log::info("device: {} ({}, {})", info_.name, info_.type, info_.driver);
}

void Context::setUpInstance(const ContextOptions& options) {
    bool debugUtils = false;
    instance_ = createInstance(validate_, &debugUtils, options.instanceExtensions);
    if (debugUtils) {
        VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mci.pfnUserCallback = debugCallback;
        mci.pUserData = this;
        auto create =
            reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create) check(create(instance_, &mci, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }

    if (options.createSurface) surface_ = options.createSurface(instance_);
}

void Context::pickPhysicalDevice(const ContextOptions& options) {
    // Pick: the named device, else discrete > integrated > virtual > cpu, among those with 1.3.
    auto rank = [](const DeviceInfo& i) { return i.type == "discrete" ? 0 : i.type == "integrated" ? 1 : i.type == "virtual" ? 2 : 3; };
    std::vector<std::string> names;
    int best = -1;
    auto devs = physicalDevices(instance_);
    for (size_t i = 0; i < devs.size(); ++i) {
        DeviceInfo di = describe(devs[i]);
        names.push_back(di.name);
        if (VK_API_VERSION_MINOR(di.apiVersion) < 3 && VK_API_VERSION_MAJOR(di.apiVersion) == 1) continue;
        if (!options.device.empty()) {
            std::string lower = di.name, want = options.device;
            std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
            std::transform(want.begin(), want.end(), want.begin(), ::tolower);
            if (lower.find(want) == std::string::npos) continue;
        }
        if (best < 0 || rank(di) < rank(describe(devs[size_t(best)]))) best = int(i);
    }
    if (best < 0) {
        if (devs.empty()) throw Error("vulkan", "no Vulkan device found (install mesa-vulkan-drivers)");
        throw Error("vulkan", options.device.empty()
                                  ? "no Vulkan 1.3 device found"
                                  : fmt::format("no Vulkan 1.3 device matches '{}' (have: {})", options.device, fmt::join(names, ", ")));
    }
    phys_ = devs[size_t(best)];
    info_ = describe(phys_);
    vkGetPhysicalDeviceProperties(phys_, &props_);
    vkGetPhysicalDeviceMemoryProperties(phys_, &memProps_);
}

void Context::pickQueueFamily() {
    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(phys_, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> qf(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(phys_, &nq, qf.data());
    bool foundQueue = false;
    for (uint32_t i = 0; i < nq; ++i) {
        VkBool32 present = VK_TRUE;
        if (surface_) vkGetPhysicalDeviceSurfaceSupportKHR(phys_, i, surface_, &present);
        if ((qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && present) {
            queueFamily_ = i;
            foundQueue = true;
            timestamps_ = qf[i].timestampValidBits > 0 && props_.limits.timestampComputeAndGraphics;
            break;
        }
    }
    if (!foundQueue) throw Error("vulkan", fmt::format("{}: no graphics+compute queue", info_.name));
}

void Context::createDevice() {
    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(phys_, &supported);
    if (!supported.shaderStorageImageWriteWithoutFormat)
        throw Error("vulkan", fmt::format("{}: lacks shaderStorageImageWriteWithoutFormat", info_.name));
    // The G-buffer's vertices carry a clip distance (the mirrored view of render.planar_reflection).
    if (!supported.shaderClipDistance) throw Error("vulkan", fmt::format("{}: lacks shaderClipDistance", info_.name));
    anisotropy_ = supported.samplerAnisotropy;
    VkPhysicalDeviceVulkan12Features has12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 has{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    has.pNext = &has12;
    vkGetPhysicalDeviceFeatures2(phys_, &has);
    int64_ = supported.shaderInt64;
    int64Atomics_ = int64_ && has12.shaderBufferInt64Atomics;

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.timelineSemaphore = VK_TRUE;
    f12.hostQueryReset = VK_TRUE;
    f12.shaderBufferInt64Atomics = int64Atomics_;
    f12.pNext = &f13;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &f12;
    f2.features.shaderStorageImageWriteWithoutFormat = VK_TRUE;
    f2.features.shaderClipDistance = VK_TRUE;
    f2.features.samplerAnisotropy = anisotropy_;
    f2.features.imageCubeArray = supported.imageCubeArray;
    f2.features.depthClamp = supported.depthClamp;
    f2.features.shaderInt64 = int64_;
    // Not used by the product's shaders; on so that a double-precision experiment (a reference
    // for a float formula, as in docs/geometry.md's depth-plane study) runs under validation.
    f2.features.shaderFloat64 = supported.shaderFloat64;
    geometryShader_ = supported.geometryShader;
    f2.features.geometryShader = geometryShader_;
    // The visibility resolve writes multisampled G-buffers (render/visibility.h).
    f2.features.shaderStorageImageMultisample = supported.shaderStorageImageMultisample;

    float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queueFamily_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    std::vector<const char*> exts = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (surface_) exts.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &f2;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    check(vkCreateDevice(phys_, &dci, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
    cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
    if (!cmdPushDescriptorSet) throw Error("vulkan", fmt::format("{}: lacks VK_KHR_push_descriptor", info_.name));

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT | VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pci.queueFamilyIndex = queueFamily_;
    check(vkCreateCommandPool(device_, &pci, nullptr, &pool_), "vkCreateCommandPool");

    VkSemaphoreTypeCreateInfo sti{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    sti.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    sci.pNext = &sti;
    check(vkCreateSemaphore(device_, &sci, nullptr, &timeline_), "vkCreateSemaphore");
}

Context::~Context() { release(); }

void Context::release() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroySemaphore(device_, timeline_, nullptr);
        vkDestroyCommandPool(device_, pool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    if (messenger_) {
        auto destroy =
            reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    device_ = VK_NULL_HANDLE, surface_ = VK_NULL_HANDLE, messenger_ = VK_NULL_HANDLE, instance_ = VK_NULL_HANDLE;
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags props, VkMemoryPropertyFlags preferred) const {
    if (preferred)
        for (uint32_t i = 0; i < memProps_.memoryTypeCount; ++i)
            if ((typeBits & (1u << i)) && (memProps_.memoryTypes[i].propertyFlags & (props | preferred)) == (props | preferred)) return i;
    for (uint32_t i = 0; i < memProps_.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (memProps_.memoryTypes[i].propertyFlags & props) == props) return i;
    throw Error("vulkan", "no suitable memory type");
}

VkDeviceMemory Context::allocate(VkMemoryRequirements req, VkMemoryPropertyFlags props, VkMemoryPropertyFlags preferred) {
    if (budget_ && allocated_ + req.size > budget_)
        throw Error("vulkan", fmt::format("out of GPU memory: {} MiB requested beyond the budget of {} MiB",
                                          (req.size + (1 << 20) - 1) >> 20, budget_ >> 20));
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = findMemoryType(req.memoryTypeBits, props, preferred);
    VkDeviceMemory mem = VK_NULL_HANDLE;
    check(vkAllocateMemory(device_, &ai, nullptr, &mem), "vkAllocateMemory");
    allocated_ += req.size;
    peak_ = std::max(peak_, allocated_);
    return mem;
}

void Context::free(VkDeviceMemory mem, VkDeviceSize size) {
    if (!mem) return;
    vkFreeMemory(device_, mem, nullptr);
    allocated_ -= size;
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(device_, &ai, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    try {
        check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
        record(cmd);
        check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
        uint64_t signal = ++timelineValue_;
        VkSemaphoreSubmitInfo ss{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
        ss.semaphore = timeline_;
        ss.value = signal;
        ss.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        VkCommandBufferSubmitInfo cs{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
        cs.commandBuffer = cmd;
        VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
        si.commandBufferInfoCount = 1;
        si.pCommandBufferInfos = &cs;
        si.signalSemaphoreInfoCount = 1;
        si.pSignalSemaphoreInfos = &ss;
        check(vkQueueSubmit2(queue_, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit2");
        VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
        wi.semaphoreCount = 1;
        wi.pSemaphores = &timeline_;
        wi.pValues = &signal;
        check(vkWaitSemaphores(device_, &wi, UINT64_MAX), "vkWaitSemaphores");
    } catch (...) {
        vkFreeCommandBuffers(device_, pool_, 1, &cmd);
        throw;
    }
    vkFreeCommandBuffers(device_, pool_, 1, &cmd);
}

}  // namespace afterglow::gpu
