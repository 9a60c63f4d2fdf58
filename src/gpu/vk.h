#pragma once
// Vulkan C API plus the project's result check: every VkResult is checked.
#include <vulkan/vulkan.h>

#include <string>

namespace afterglow::gpu {

const char* resultName(VkResult r);
// Throws Error("vulkan", "<what>: <result>") unless r is VK_SUCCESS.
void check(VkResult r, const char* what);

}  // namespace afterglow::gpu
