#include "compute/buffer.h"

#include "compute/commands.h"
#include "compute/vk_check.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>

namespace btf::compute {
namespace {

const char* useName(MemoryUse use) {
  switch (use) {
    case MemoryUse::Device: return "device";
    case MemoryUse::Upload: return "upload";
    case MemoryUse::Readback: return "readback";
  }
  return "?";
}

}  // namespace

int findMemoryType(const VkPhysicalDeviceMemoryProperties& memory, std::uint32_t typeBits,
                   VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred, VkMemoryPropertyFlags avoided) {
  int best = -1;
  int bestScore = -1;
  for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if (!(typeBits & (1u << i)) || (flags & required) != required) continue;
    // Preferred flags count most; an avoided flag costs less than one preferred.
    const int score = 4 * std::popcount(flags & preferred) + 2 * (std::popcount(flags & avoided) == 0);
    if (score > bestScore) {
      best = static_cast<int>(i);
      bestScore = score;
    }
  }
  return best;
}

Buffer createBuffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use) {
  BTF_CHECK(size > 0);
  Buffer result;
  result.size = size;
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(context.device(), &info, nullptr, &result.buffer));

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(context.device(), result.buffer, &requirements);
  constexpr VkMemoryPropertyFlags kMappable = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  VkMemoryPropertyFlags required = 0, preferred = 0, avoided = 0;
  switch (use) {
    case MemoryUse::Device:
      required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      // Mapping device memory of a discrete GPU (a small BAR window) is
      // avoided; on unified memory it saves every staging copy.
      if (context.unifiedMemory()) preferred = kMappable;
      else avoided = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      break;
    case MemoryUse::Upload:
      required = kMappable;
      if (!context.unifiedMemory()) avoided = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      break;
    case MemoryUse::Readback:
      required = kMappable;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
  }
  const int type = findMemoryType(context.memoryProperties(), requirements.memoryTypeBits, required, preferred, avoided);
  if (type < 0) {
    vkDestroyBuffer(context.device(), result.buffer, nullptr);
    fail("device '{}' has no memory type for a {} buffer of {} bytes", context.deviceInfo().name, useName(use), size);
  }

  VkMemoryAllocateInfo allocate{};

  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = static_cast<std::uint32_t>(type);
  const VkResult allocated = vkAllocateMemory(context.device(), &allocate, nullptr, &result.memory);
  if (allocated != VK_SUCCESS) {
    vkDestroyBuffer(context.device(), result.buffer, nullptr);
    fail("could not allocate {} MiB of {} memory on '{}' ({})", (requirements.size + (1 << 20) - 1) >> 20,
         useName(use), context.deviceInfo().name, vkResultName(allocated));
  }
  VK_CHECK(vkBindBufferMemory(context.device(), result.buffer, result.memory, 0));
  const VkMemoryPropertyFlags flags = context.memoryProperties().memoryTypes[type].propertyFlags;
  // Device buffers are mapped only on unified memory: elsewhere a host-visible
  // device-local type is a small BAR window with slow uncached reads.
  const bool map = use != MemoryUse::Device || context.unifiedMemory();
  if (map && (flags & kMappable) == kMappable)
    VK_CHECK(vkMapMemory(context.device(), result.memory, 0, VK_WHOLE_SIZE, 0, &result.data));
  return result;
}

void destroyBuffer(const Context& context, Buffer& buffer) {
  if (buffer.memory && buffer.data) vkUnmapMemory(context.device(), buffer.memory);
  if (buffer.buffer) vkDestroyBuffer(context.device(), buffer.buffer, nullptr);
  if (buffer.memory) vkFreeMemory(context.device(), buffer.memory, nullptr);
  buffer = Buffer{};
}

void uploadBuffer(Context& context, const Buffer& buffer, const void* data, std::size_t bytes, VkDeviceSize offset) {
  BTF_CHECK(offset + bytes <= buffer.size);
  if (bytes == 0) return;
  if (buffer.data) {
    std::memcpy(static_cast<std::byte*>(buffer.data) + offset, data, bytes);
    return;
  }
  Buffer staging = createBuffer(context, bytes, 0, MemoryUse::Upload);
  std::memcpy(staging.data, data, bytes);
  submitAndWait(context, [&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.buffer, buffer.buffer, 1, &region);
  });
  destroyBuffer(context, staging);
}

void readbackBuffer(Context& context, const Buffer& buffer, void* data, std::size_t bytes, VkDeviceSize offset) {
  BTF_CHECK(offset + bytes <= buffer.size);
  if (bytes == 0) return;
  if (buffer.data) {
    std::memcpy(data, static_cast<const std::byte*>(buffer.data) + offset, bytes);
    return;
  }
  Buffer staging = createBuffer(context, bytes, 0, MemoryUse::Readback);
  submitAndWait(context, [&](VkCommandBuffer cmd) {
    const VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cmd, buffer.buffer, staging.buffer, 1, &region);
    hostReadBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  });
  std::memcpy(data, staging.data, bytes);
  destroyBuffer(context, staging);
}

}  // namespace btf::compute
