#include "compute/instance.h"

#include "compute/vk_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace btf::compute {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kMinimumApi = VK_API_VERSION_1_2;
constexpr std::uint32_t kPreferredApi = VK_API_VERSION_1_3;

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT type,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  const char* kind = (type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT)    ? "validation"
                     : (type & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) ? "performance"
                                                                                : "general";
  static_cast<MessageLog*>(user)->record(
      fmt::format("[{} {}] {}", level, kind, data && data->pMessage ? data->pMessage : "(no text)"));
  return VK_FALSE;  // never abort the call that triggered the message
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(MessageLog* log) {
  VkDebugUtilsMessengerCreateInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = onDebugMessage;
  info.pUserData = log;
  return info;
}

bool hasLayer(const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateInstanceLayerProperties(&count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(count);
  if (vkEnumerateInstanceLayerProperties(&count, layers.data()) < 0) return false;
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& p) { return std::strcmp(p.layerName, name) == 0; });
}

bool hasInstanceExtension(const char* layer, const char* name) {
  std::uint32_t count = 0;
  if (vkEnumerateInstanceExtensionProperties(layer, &count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> extensions(count);
  if (vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data()) < 0) return false;
  return std::any_of(extensions.begin(), extensions.end(),
                     [&](const VkExtensionProperties& p) { return std::strcmp(p.extensionName, name) == 0; });
}

}  // namespace

void MessageLog::record(std::string text) {
  const std::lock_guard lock(mutex_);
  messages_.push_back(std::move(text));
}

std::size_t MessageLog::count() const {
  const std::lock_guard lock(mutex_);
  return messages_.size();
}

std::vector<std::string> MessageLog::messages() const {
  const std::lock_guard lock(mutex_);
  return messages_;
}

void MessageLog::clear() {
  const std::lock_guard lock(mutex_);
  messages_.clear();
}

bool validationRequestedByEnvironment() {
  const char* value = std::getenv("BTFTILE_VALIDATION");
  return value && std::strcmp(value, "1") == 0;
}

std::string noDriverMessage() {
  const char* files = std::getenv("VK_DRIVER_FILES");
  const char* legacy = std::getenv("VK_ICD_FILENAMES");
  return fmt::format(
      "no Vulkan driver found (is mesa-vulkan-drivers installed? VK_DRIVER_FILES={}{}); for the CPU "
      "driver lavapipe set VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json",
      files ? files : "(unset)", legacy ? fmt::format(", VK_ICD_FILENAMES={}", legacy) : "");
}

std::string formatVulkanVersion(std::uint32_t version) {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(version), VK_API_VERSION_MINOR(version),
                     VK_API_VERSION_PATCH(version));
}

Result<Instance> createInstance(const InstanceOptions& options) {
  std::uint32_t loaderVersion = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&loaderVersion) != VK_SUCCESS) loaderVersion = VK_API_VERSION_1_0;
  if (loaderVersion < kMinimumApi)
    return Result<Instance>::failure(fmt::format(
        "the Vulkan loader supports only Vulkan {}; btftile needs 1.2 or newer (update libvulkan1)",
        formatVulkanVersion(loaderVersion)));

  Instance result;
  result.apiVersion = std::min(loaderVersion, kPreferredApi);
  result.loaderVersion = loaderVersion;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  bool debugUtils = false;
  if (options.validation) {
    if (!hasLayer(kValidationLayer))
      return Result<Instance>::failure(fmt::format(
          "Vulkan validation was requested (BTFTILE_VALIDATION=1 or by the caller) but {} is not "
          "installed (Debian: apt install vulkan-validationlayers)",
          kValidationLayer));
    layers.push_back(kValidationLayer);
    result.validation = true;
  }
  if (options.log && (hasInstanceExtension(nullptr, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) ||
                      (options.validation && hasInstanceExtension(kValidationLayer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME)))) {
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    debugUtils = true;
  }

  for (const std::string& name : options.extensions) {
    if (!hasInstanceExtension(nullptr, name.c_str()))
      return Result<Instance>::failure(fmt::format("the Vulkan loader lacks the instance extension {}", name));
    extensions.push_back(name.c_str());
  }

  VkApplicationInfo app{};

  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = options.applicationName;
  app.pEngineName = "btftile";
  app.apiVersion = result.apiVersion;

  // Chained into the create info so messages from vkCreateInstance itself are
  // recorded too.
  VkDebugUtilsMessengerCreateInfoEXT messenger = messengerInfo(options.log);
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pNext = debugUtils ? &messenger : nullptr;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();

  const VkResult created = vkCreateInstance(&info, nullptr, &result.instance);
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER) return Result<Instance>::failure(noDriverMessage());
  if (created != VK_SUCCESS)
    return Result<Instance>::failure(fmt::format("vkCreateInstance failed with {}", vkResultName(created)));

  if (debugUtils) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(result.instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create || create(result.instance, &messenger, nullptr, &result.messenger) != VK_SUCCESS) {
      destroyInstance(result);
      return Result<Instance>::failure("could not create the Vulkan debug-utils messenger");
    }
  }
  return result;
}

void destroyInstance(Instance& instance) {
  if (instance.messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance.instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance.instance, instance.messenger, nullptr);
  }
  if (instance.instance) vkDestroyInstance(instance.instance, nullptr);
  instance = Instance{};
}

}  // namespace btf::compute
