#pragma once
// The Vulkan context btftile computes with: instance (optional validation),
// the chosen physical device (compute/device_select.h), a logical device with
// one compute queue, and a command pool for that queue.
//
// A Context is used from one thread at a time (its command pool and queue are
// externally synchronised objects); the validation log is thread-safe.
#include "compute/device_select.h"
#include "compute/instance.h"
#include "compute/result.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace btf::compute {

struct ContextOptions {
  // Enable VK_LAYER_KHRONOS_validation. BTFTILE_VALIDATION=1 enables it too.
  bool validation = false;
  // Case-insensitive substring of the device name; empty: BTFTILE_DEVICE, else
  // the preferred device (discrete > integrated > virtual > CPU).
  std::string device;
  // Where validation messages go; a caller that keeps it can still read the
  // messages of the context's destruction (leaked objects). Null: a new log.
  std::shared_ptr<MessageLog> log;
  // Treat the device as a discrete GPU with separate memory even when it is
  // not: device buffers are never mapped, so every transfer takes the staging
  // path. For tests of that path on lavapipe.
  bool forceStaging = false;
  // The queue must also do graphics (raster renderer, viewer): a family with
  // graphics and compute is chosen; creation fails if the device has none.
  bool graphics = false;
  // Extra instance and device extensions (the viewer's surface and swapchain).
  std::vector<std::string> instanceExtensions;
  std::vector<std::string> deviceExtensions;
};

class Context {
public:
  // Fails (no driver, no usable device, validation layer missing, device
  // creation failed) with a message saying why and what to try.
  static Result<std::unique_ptr<Context>> create(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_.instance; }
  VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queueFamily() const { return queueFamily_; }
  VkCommandPool commandPool() const { return commandPool_; }
  std::uint32_t apiVersion() const { return apiVersion_; }  // of the logical device
  const DeviceInfo& deviceInfo() const { return info_; }
  const VkPhysicalDeviceLimits& limits() const { return limits_; }
  const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return memory_; }
  // True on integrated and CPU devices: device-local memory is host-visible
  // and fast to map, so buffers need no staging copies.
  bool unifiedMemory() const { return unifiedMemory_; }
  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet() const { return cmdPushDescriptorSet_; }

  bool validationEnabled() const { return instance_.validation; }
  // Warnings and errors from the validation layer / driver since creation or
  // the last clearMessages(). Tests fail when the count is not zero.
  std::size_t messageCount() const { return log_->count(); }
  std::vector<std::string> messages() const { return log_->messages(); }
  void clearMessages() { log_->clear(); }
  const std::shared_ptr<MessageLog>& messageLog() const { return log_; }

  // Blocks until the queue is idle (e.g. before destroying resources).
  void waitIdle() const;

private:
  Context() = default;

  std::shared_ptr<MessageLog> log_;  // stable address for the messenger; never null
  Instance instance_;
  VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queueFamily_ = 0;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  std::uint32_t apiVersion_ = 0;
  DeviceInfo info_;
  VkPhysicalDeviceLimits limits_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  bool unifiedMemory_ = false;
  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet_ = nullptr;
};

}  // namespace btf::compute
