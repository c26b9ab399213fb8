#pragma once
// Offscreen images for the raster renderer (compute/gpu_renderer.h): a 2D
// image with its own memory and view (colour or depth), the layout
// transitions dynamic rendering needs, and a copy into a buffer so that later
// compute passes and the host read the pixels as plain arrays (row-major,
// row 0 = image top, tightly packed).
#include "compute/buffer.h"
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <cstdint>

namespace btf::compute {

struct Image2D {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  std::uint32_t width = 0, height = 0;
};

// Device-local, optimal tiling. Depth formats get the depth aspect. usage
// gains TRANSFER_SRC so every image can be copied out. Preconditions: width,
// height in 1..16384. Throws btf::Error (naming the format and size) when
// no memory type fits or Vulkan fails.
Image2D createImage2D(const Context& context, std::uint32_t width, std::uint32_t height, VkFormat format,
                      VkImageUsageFlags usage);
void destroyImage2D(const Context& context, Image2D& image);  // no-op for an empty Image2D

// A pipeline barrier moving the whole image from `from` to `to`, ordering
// (srcStage, srcAccess) before (dstStage, dstAccess).
void transitionImage(VkCommandBuffer cmd, const Image2D& image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess);
// The same for any image with one mip and one layer (e.g. a swapchain image).
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                     VkImageLayout to, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                     VkPipelineStageFlags dstStage, VkAccessFlags dstAccess);

// Records a copy of the whole image (in TRANSFER_SRC_OPTIMAL layout) into
// `buffer` at offset 0, tightly packed rows. Precondition: buffer.size >=
// width × height × texelBytes.
void copyImageToBuffer(VkCommandBuffer cmd, const Image2D& image, const Buffer& buffer);

}  // namespace btf::compute
