#pragma once
// The window side of `btftile view` (issue #5 part 8; DESIGN.md "Rendering"):
// a VkSurfaceKHR's swapchain, the render pass the ImGui overlay draws with, and
// the per-frame synchronisation. The viewer writes each frame into the
// acquired image with a transfer (copy from a host buffer today, a blit from
// the GPU renderer's target later), then draws the overlay on top in one render
// pass (load, not clear), and optionally copies the finished image back for a
// screenshot — so swapchain images are created with TRANSFER_DST and
// TRANSFER_SRC usage besides COLOR_ATTACHMENT.
//
// One frame in flight: the host renders the next frame while nothing else is
// queued, which is what a CPU-bound frame source wants and keeps the
// synchronisation obvious. Acquire semaphores are per frame, render-complete
// semaphores per swapchain image (a presented image's semaphore may only be
// reused once that image is acquired again).
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

namespace btf::app {

struct SwapchainImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VkSemaphore renderComplete = VK_NULL_HANDLE;
};

// The frame being recorded: the acquired image and a command buffer in the
// recording state. Valid until present().
struct SwapchainFrame {
  std::uint32_t imageIndex = 0;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkImage image = VK_NULL_HANDLE;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
};

class Swapchain {
public:
  // Precondition: `surface` belongs to context's instance and the context's
  // queue family can present to it (else btf::Error naming the device).
  // width × height in pixels: the window's framebuffer size (> 0).
  Swapchain(compute::Context& context, VkSurfaceKHR surface, int width, int height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Rebuilds for a new framebuffer size (e.g. after a resize or an
  // out-of-date result). Waits for the device first.
  void recreate(int width, int height);

  // Waits for the previous frame, acquires an image and begins a command
  // buffer. Returns false when the swapchain is out of date (the caller
  // recreates it and skips the frame). The image is in UNDEFINED layout.
  bool acquire(SwapchainFrame& frame);
  // Ends the command buffer, submits it (waiting on the acquire) and presents.
  // Precondition: the image is in PRESENT_SRC_KHR layout. Returns false when the
  // swapchain should be recreated (suboptimal or out of date).
  bool present(const SwapchainFrame& frame);
  // Blocks until the last submitted frame has finished (e.g. before reading a
  // screenshot buffer it wrote).
  void waitForFrame();

  VkFormat format() const { return format_; }
  VkExtent2D extent() const { return extent_; }
  VkRenderPass renderPass() const { return renderPass_; }
  std::uint32_t imageCount() const { return static_cast<std::uint32_t>(images_.size()); }
  std::uint32_t minImageCount() const { return minImageCount_; }
  VkPresentModeKHR presentMode() const { return presentMode_; }
  // True when the format stores blue first (B8G8R8A8): bytes are written BGRA.
  bool bgra() const { return format_ == VK_FORMAT_B8G8R8A8_UNORM; }

private:
  void create(int width, int height);
  void destroyImages();

  compute::Context& context_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR colourSpace_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
  VkExtent2D extent_{};
  std::uint32_t minImageCount_ = 2;
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  std::vector<SwapchainImage> images_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkSemaphore imageAcquired_ = VK_NULL_HANDLE;
  VkFence frameDone_ = VK_NULL_HANDLE;
  bool submitted_ = false;  // frameDone_ will be signalled by a submission
};

// Records a layout transition of a whole colour image (one mip, one layer)
// with the given access masks and stages.
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess);

}  // namespace btf::app
