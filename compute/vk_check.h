#pragma once
// VK_CHECK: evaluates a Vulkan call in every build type and throws btf::Error
// naming the call and its VkResult when it fails. Vulkan failures at run time
// are usually environmental (out of memory, lost device), so they are reported
// to the user rather than asserted.
#include "engine/util/error.h"

#include <vulkan/vulkan.h>

#include <string>

namespace btf::compute {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" etc.; "VkResult(<n>)" for unknown codes.
std::string vkResultName(VkResult result);

}  // namespace btf::compute

#define VK_CHECK(call)                                                                                  \
  do {                                                                                                  \
    const VkResult vkCheckResult_ = (call);                                                             \
    if (vkCheckResult_ < 0)                                                                             \
      ::btf::fail("Vulkan call {} failed with {} ({}:{})", #call,                                       \
                  ::btf::compute::vkResultName(vkCheckResult_), __FILE__, __LINE__);                    \
  } while (0)
