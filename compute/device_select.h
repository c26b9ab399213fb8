#pragma once
// Which Vulkan physical device btftile uses. Any device with Vulkan >= 1.3
// (the shaders are SPIR-V 1.6), a compute queue and VK_KHR_push_descriptor is
// usable; discrete GPUs are
// preferred over integrated, virtual and CPU devices, and CPU devices
// (lavapipe) are accepted, so btftile runs headless without a GPU.
#include "compute/result.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace btf::compute {

enum class DeviceKind { Discrete, Integrated, Virtual, Cpu, Other };
const char* deviceKindName(DeviceKind kind);  // "discrete GPU", ..., "CPU"

struct DeviceInfo {
  std::uint32_t index = 0;        // position in vkEnumeratePhysicalDevices
  std::string name;
  DeviceKind kind = DeviceKind::Other;
  std::uint32_t apiVersion = 0;   // VK_MAKE_API_VERSION
  std::string driverName;         // e.g. "llvmpipe", empty before Vulkan 1.2
  std::string driverInfo;         // e.g. "Mesa 22.3.6 (LLVM 15.0.6)"
  std::uint64_t deviceLocalBytes = 0;  // sum of device-local heaps
  std::int32_t computeQueueFamily = -1;
  std::int32_t graphicsQueueFamily = -1;  // a family with graphics and compute, -1 if none
  bool usable = false;
  std::string unusableReason;     // why not, when !usable
};

// Environment override: BTFTILE_DEVICE=<case-insensitive substring of the name>.
std::string deviceFilterFromEnvironment();

// The index into `devices` btftile uses: with a non-empty `nameFilter`, the
// best usable device whose name contains it; otherwise the best usable one.
// On failure the message lists the devices and why each was not taken.
Result<std::size_t> pickDevice(std::span<const DeviceInfo> devices, std::string_view nameFilter);

// Properties of one physical device (instance API >= 1.1).
DeviceInfo describeDevice(VkPhysicalDevice device, std::uint32_t index);

struct DeviceList {
  std::uint32_t loaderVersion = 0;  // the Vulkan loader's instance version
  std::vector<DeviceInfo> devices;
  int chosen = -1;          // index into devices, -1 when none is usable
  std::string chooseError;  // why none was chosen
};

// Every device the Vulkan loader reports and the one btftile would pick
// (honouring `nameFilter`, or BTFTILE_DEVICE when it is empty). Fails only
// when no instance can be made or no device exists (no driver).
Result<DeviceList> listDevices(std::string_view nameFilter = {});

}  // namespace btf::compute
