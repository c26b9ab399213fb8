#include "compute/context.h"

#include "compute/vk_check.h"

#include <fmt/format.h>

#include <algorithm>

namespace btf::compute {

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
  using R = Result<std::unique_ptr<Context>>;
  std::unique_ptr<Context> context(new Context());
  context->log_ = options.log ? options.log : std::make_shared<MessageLog>();

  InstanceOptions instanceOptions;
  instanceOptions.validation = options.validation || validationRequestedByEnvironment();
  instanceOptions.log = context->log_.get();
  instanceOptions.extensions = options.instanceExtensions;
  Result<Instance> instance = createInstance(instanceOptions);
  if (!instance) return R::failure(instance.error());
  context->instance_ = instance.value();
  // From here on the destructor cleans up whatever was made.

  std::uint32_t count = 0;
  VkResult enumerated = vkEnumeratePhysicalDevices(context->instance_.instance, &count, nullptr);
  std::vector<VkPhysicalDevice> physical(count);
  if (enumerated == VK_SUCCESS && count > 0)
    enumerated = vkEnumeratePhysicalDevices(context->instance_.instance, &count, physical.data());
  if (enumerated < 0)
    return R::failure(fmt::format("vkEnumeratePhysicalDevices failed with {}", vkResultName(enumerated)));
  std::vector<DeviceInfo> devices;
  for (std::uint32_t i = 0; i < count; ++i) devices.push_back(describeDevice(physical[i], i));
  const std::string filter = options.device.empty() ? deviceFilterFromEnvironment() : options.device;
  Result<std::size_t> chosen = pickDevice(devices, filter);
  if (!chosen) return R::failure(chosen.error());

  Context& c = *context;
  c.info_ = devices[chosen.value()];
  c.physicalDevice_ = physical[chosen.value()];
  c.queueFamily_ = static_cast<std::uint32_t>(c.info_.computeQueueFamily);
  if (options.graphics) {
    if (c.info_.graphicsQueueFamily < 0)
      return R::failure(fmt::format("'{}' has no queue family that does both graphics and compute", c.info_.name));
    c.queueFamily_ = static_cast<std::uint32_t>(c.info_.graphicsQueueFamily);
  }
  c.apiVersion_ = std::min(c.info_.apiVersion, c.instance_.apiVersion);
  if (c.apiVersion_ < VK_API_VERSION_1_3)
    return R::failure(fmt::format("the Vulkan loader offers only Vulkan {}; btftile's shaders need 1.3 (update libvulkan1)",
                                  formatVulkanVersion(c.instance_.apiVersion)));
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(c.physicalDevice_, &properties);
  c.limits_ = properties.limits;
  vkGetPhysicalDeviceMemoryProperties(c.physicalDevice_, &c.memory_);
  c.unifiedMemory_ =
      !options.forceStaging && (c.info_.kind == DeviceKind::Integrated || c.info_.kind == DeviceKind::Cpu);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{};
  queueInfo.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queueInfo.queueFamilyIndex = c.queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;
  std::vector<const char*> extensions{VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  for (const std::string& name : options.deviceExtensions) extensions.push_back(name.c_str());
  // Device selection checked support; LocalSizeId (emitted by glslang for
  // Vulkan 1.3) needs it enabled.
  VkPhysicalDeviceVulkan13Features features13{};
  features13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  features13.maintenance4 = VK_TRUE;
  VkDeviceCreateInfo deviceInfo{};
  deviceInfo.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  deviceInfo.pNext = &features13;
  deviceInfo.queueCreateInfoCount = 1;
  deviceInfo.pQueueCreateInfos = &queueInfo;
  deviceInfo.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  deviceInfo.ppEnabledExtensionNames = extensions.data();
  const VkResult created = vkCreateDevice(c.physicalDevice_, &deviceInfo, nullptr, &c.device_);
  if (created != VK_SUCCESS)
    return R::failure(fmt::format("could not create a Vulkan device on '{}': vkCreateDevice returned {}", c.info_.name,
                                  vkResultName(created)));
  vkGetDeviceQueue(c.device_, c.queueFamily_, 0, &c.queue_);

  c.cmdPushDescriptorSet_ =
      reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(c.device_, "vkCmdPushDescriptorSetKHR"));
  if (!c.cmdPushDescriptorSet_)
    return R::failure(fmt::format("'{}' reports VK_KHR_push_descriptor but has no vkCmdPushDescriptorSetKHR", c.info_.name));

  VkCommandPoolCreateInfo poolInfo{};

  poolInfo.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT | VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = c.queueFamily_;
  const VkResult pool = vkCreateCommandPool(c.device_, &poolInfo, nullptr, &c.commandPool_);
  if (pool != VK_SUCCESS)
    return R::failure(fmt::format("vkCreateCommandPool failed with {}", vkResultName(pool)));
  return context;
}

Context::~Context() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  destroyInstance(instance_);
}

void Context::waitIdle() const { VK_CHECK(vkQueueWaitIdle(queue_)); }

}  // namespace btf::compute
