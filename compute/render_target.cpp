// Offscreen images (render_target.h).
#include "compute/render_target.h"

#include "compute/vk_check.h"

#include <fmt/format.h>

namespace btf::compute {
namespace {

bool isDepthFormat(VkFormat format) {
  return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM || format == VK_FORMAT_D24_UNORM_S8_UINT ||
         format == VK_FORMAT_D32_SFLOAT_S8_UINT || format == VK_FORMAT_X8_D24_UNORM_PACK32;
}

}  // namespace

Image2D createImage2D(const Context& context, std::uint32_t width, std::uint32_t height, VkFormat format,
                      VkImageUsageFlags usage) {
  BTF_CHECK(width >= 1 && height >= 1 && width <= 16384 && height <= 16384);
  VkDevice device = context.device();
  Image2D result;
  result.format = format;
  result.width = width;
  result.height = height;
  result.aspect = isDepthFormat(format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;

  VkImageCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(device, &info, nullptr, &result.image));

  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, result.image, &requirements);
  const int type = findMemoryType(context.memoryProperties(), requirements.memoryTypeBits,
                                  VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, 0);
  if (type < 0) {
    destroyImage2D(context, result);
    fail("device '{}' has no memory type for a {}×{} image of format {}", context.deviceInfo().name, width, height,
         static_cast<int>(format));
  }
  VkMemoryAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  allocate.allocationSize = requirements.size;
  allocate.memoryTypeIndex = static_cast<std::uint32_t>(type);
  const VkResult allocated = vkAllocateMemory(device, &allocate, nullptr, &result.memory);
  if (allocated != VK_SUCCESS) {
    destroyImage2D(context, result);
    fail("could not allocate a {}×{} image on '{}' ({})", width, height, context.deviceInfo().name,
         vkResultName(allocated));
  }
  VK_CHECK(vkBindImageMemory(device, result.image, result.memory, 0));

  VkImageViewCreateInfo viewInfo{};
  viewInfo.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
  viewInfo.image = result.image;
  viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
  viewInfo.format = format;
  viewInfo.subresourceRange = {result.aspect, 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &result.view));
  return result;
}

void destroyImage2D(const Context& context, Image2D& image) {
  VkDevice device = context.device();
  if (image.view) vkDestroyImageView(device, image.view, nullptr);
  if (image.image) vkDestroyImage(device, image.image, nullptr);
  if (image.memory) vkFreeMemory(device, image.memory, nullptr);
  image = Image2D{};
}

void transitionImage(VkCommandBuffer cmd, const Image2D& image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess) {
  transitionImage(cmd, image.image, image.aspect, from, to, srcStage, srcAccess, dstStage, dstAccess);
}

void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                     VkImageLayout to, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                     VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
  VkImageMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
  barrier.srcAccessMask = srcAccess;
  barrier.dstAccessMask = dstAccess;
  barrier.oldLayout = from;
  barrier.newLayout = to;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = {aspect, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &barrier);
}

void copyImageToBuffer(VkCommandBuffer cmd, const Image2D& image, const Buffer& buffer) {
  VkBufferImageCopy region{};
  region.bufferOffset = 0;
  region.bufferRowLength = 0;  // tightly packed
  region.bufferImageHeight = 0;
  region.imageSubresource = {image.aspect, 0, 0, 1};
  region.imageExtent = {image.width, image.height, 1};
  vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer.buffer, 1, &region);
}

}  // namespace btf::compute
