#pragma once
// The Vulkan instance: API version, optional validation layer, and a
// debug-utils messenger that records every warning and error message so a
// test can fail on any of them.
#include "compute/result.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace btf::compute {

// Validation/driver messages of severity warning or error, in arrival order.
// Thread-safe: drivers may call the messenger from their own threads.
class MessageLog {
public:
  void record(std::string text);
  std::size_t count() const;
  std::vector<std::string> messages() const;
  void clear();

private:
  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
};

struct InstanceOptions {
  bool validation = false;     // enable VK_LAYER_KHRONOS_validation (fails if it is missing)
  MessageLog* log = nullptr;   // receives warnings/errors; must outlive the instance
  const char* applicationName = "btftile";
  // More instance extensions (e.g. the window-system ones glfwGetRequiredInstanceExtensions names).
  std::vector<std::string> extensions;
};

struct Instance {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  std::uint32_t apiVersion = 0;     // what the instance was created for: 1.3, or the loader's if lower (>= 1.2)
  std::uint32_t loaderVersion = 0;  // vkEnumerateInstanceVersion, e.g. 1.3.239
  bool validation = false;
};

// Fails with a message a user can act on (no driver, loader too old, layer
// not installed) rather than throwing.
Result<Instance> createInstance(const InstanceOptions& options);
void destroyInstance(Instance& instance);

// True when the environment asks for validation: BTFTILE_VALIDATION=1.
bool validationRequestedByEnvironment();

// "no Vulkan driver found (is mesa-vulkan-drivers installed? VK_DRIVER_FILES=...)".
std::string noDriverMessage();

// "1.3.230".
std::string formatVulkanVersion(std::uint32_t version);

}  // namespace btf::compute
