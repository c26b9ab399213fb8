#include "compute/device_select.h"

#include "compute/instance.h"
#include "compute/vk_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

namespace btf::compute {
namespace {

int preference(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::Discrete: return 4;
    case DeviceKind::Integrated: return 3;
    case DeviceKind::Virtual: return 2;
    case DeviceKind::Cpu: return 1;
    case DeviceKind::Other: return 0;
  }
  return 0;
}

DeviceKind kindOf(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return DeviceKind::Discrete;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return DeviceKind::Integrated;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return DeviceKind::Virtual;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return DeviceKind::Cpu;
    default: return DeviceKind::Other;
  }
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> extensions(count);
  if (vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()) < 0) return false;
  return std::any_of(extensions.begin(), extensions.end(),
                     [&](const VkExtensionProperties& p) { return std::strcmp(p.extensionName, name) == 0; });
}

std::string describeAll(std::span<const DeviceInfo> devices) {
  std::string text;
  for (const DeviceInfo& d : devices)
    text += fmt::format("\n  [{}] {} ({}): {}", d.index, d.name, deviceKindName(d.kind),
                        d.usable ? "usable" : d.unusableReason);
  return text;
}

}  // namespace

const char* deviceKindName(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::Discrete: return "discrete GPU";
    case DeviceKind::Integrated: return "integrated GPU";
    case DeviceKind::Virtual: return "virtual GPU";
    case DeviceKind::Cpu: return "CPU";
    case DeviceKind::Other: return "other";
  }
  return "other";
}

std::string deviceFilterFromEnvironment() {
  const char* value = std::getenv("BTFTILE_DEVICE");
  return value ? value : "";
}

Result<std::size_t> pickDevice(std::span<const DeviceInfo> devices, std::string_view nameFilter) {
  if (devices.empty()) return Result<std::size_t>::failure(noDriverMessage());
  const std::string filter = lower(nameFilter);
  std::size_t best = devices.size();
  bool anyNameMatched = false;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceInfo& d = devices[i];
    if (!filter.empty() && lower(d.name).find(filter) == std::string::npos) continue;
    anyNameMatched = true;
    if (!d.usable) continue;
    // Strictly better only, so equal kinds keep the loader's order.
    if (best == devices.size() || preference(d.kind) > preference(devices[best].kind)) best = i;
  }
  if (best < devices.size()) return best;
  if (!filter.empty() && !anyNameMatched)
    return Result<std::size_t>::failure(
        fmt::format("BTFTILE_DEVICE/--device '{}' matches no Vulkan device; devices:{}", nameFilter, describeAll(devices)));
  return Result<std::size_t>::failure(
      fmt::format("no usable Vulkan device{}; devices:{}",
                  filter.empty() ? "" : fmt::format(" matching '{}'", nameFilter), describeAll(devices)));
}

DeviceInfo describeDevice(VkPhysicalDevice device, std::uint32_t index) {
  DeviceInfo info;
  info.index = index;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  vkGetPhysicalDeviceProperties(device, &properties.properties);
  // Driver properties are core in 1.2; older devices are unusable anyway.
  const bool modern = properties.properties.apiVersion >= VK_API_VERSION_1_2;
  if (modern) {
    properties.pNext = &driver;
    vkGetPhysicalDeviceProperties2(device, &properties);
    info.driverName = driver.driverName;
    info.driverInfo = driver.driverInfo;
  }
  info.name = properties.properties.deviceName;
  info.kind = kindOf(properties.properties.deviceType);
  info.apiVersion = properties.properties.apiVersion;

  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(device, &memory);
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h)
    if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) info.deviceLocalBytes += memory.memoryHeaps[h].size;

  std::uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &familyCount, families.data());
  for (std::uint32_t f = 0; f < familyCount; ++f) {
    if (families[f].queueCount > 0 && (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
      if (info.computeQueueFamily < 0) info.computeQueueFamily = static_cast<std::int32_t>(f);
      if (info.graphicsQueueFamily < 0 && (families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT))
        info.graphicsQueueFamily = static_cast<std::int32_t>(f);
    }
  }

  // The embedded shaders are SPIR-V 1.6 (glslang --target-env vulkan1.3) and
  // use LocalSizeId, which needs the 1.3 feature maintenance4.
  VkPhysicalDeviceVulkan13Features features13{};
  features13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  if (properties.properties.apiVersion >= VK_API_VERSION_1_3) {
    VkPhysicalDeviceFeatures2 features{};
    features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    features.pNext = &features13;
    vkGetPhysicalDeviceFeatures2(device, &features);
  }
  if (properties.properties.apiVersion < VK_API_VERSION_1_3)
    info.unusableReason = fmt::format("supports Vulkan {}, btftile's shaders need 1.3 (SPIR-V 1.6)",
                                      formatVulkanVersion(info.apiVersion));
  else if (!features13.maintenance4)
    info.unusableReason = "lacks the Vulkan 1.3 feature maintenance4";
  else if (info.computeQueueFamily < 0)
    info.unusableReason = "has no compute queue";
  else if (!hasDeviceExtension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME))
    info.unusableReason = "lacks " VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
  info.usable = info.unusableReason.empty();
  return info;
}

Result<DeviceList> listDevices(std::string_view nameFilter) {
  Result<Instance> instance = createInstance({});
  if (!instance) return Result<DeviceList>::failure(instance.error());
  DeviceList list;
  list.loaderVersion = instance.value().loaderVersion;
  std::uint32_t count = 0;
  VkResult enumerated = vkEnumeratePhysicalDevices(instance.value().instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  if (enumerated == VK_SUCCESS && count > 0)
    enumerated = vkEnumeratePhysicalDevices(instance.value().instance, &count, devices.data());
  if (enumerated < 0 || count == 0) {
    destroyInstance(instance.value());
    return Result<DeviceList>::failure(enumerated < 0 ? fmt::format("vkEnumeratePhysicalDevices failed with {}",
                                                                    vkResultName(enumerated))
                                                      : noDriverMessage());
  }
  for (std::uint32_t i = 0; i < count; ++i) list.devices.push_back(describeDevice(devices[i], i));
  destroyInstance(instance.value());

  const std::string filter = nameFilter.empty() ? deviceFilterFromEnvironment() : std::string(nameFilter);
  Result<std::size_t> chosen = pickDevice(list.devices, filter);
  if (chosen)
    list.chosen = static_cast<int>(chosen.value());
  else
    list.chooseError = chosen.error();
  return list;
}

}  // namespace btf::compute
