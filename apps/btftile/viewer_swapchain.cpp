// Swapchain, overlay render pass and frame synchronisation of `btftile view`
// (issue #5 part 8). See viewer_swapchain.h for the frame protocol.
#include "apps/btftile/viewer_swapchain.h"

#include "compute/render_target.h"

#include "compute/vk_check.h"
#include "engine/util/error.h"

#include <algorithm>
#include <array>
#include <limits>

namespace btf::app {
namespace {

// UNORM targets: the viewer writes sRGB-encoded bytes itself, and ImGui's
// colours are authored for a non-sRGB target.
VkSurfaceFormatKHR chooseFormat(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  std::uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &count, formats.data()));
  for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  fail("the window surface offers neither B8G8R8A8_UNORM nor R8G8B8A8_UNORM ({} formats)", count);
}

// Mailbox or immediate keep the frame rate the renderer's (no vsync wait in
// scripted runs under Xvfb); FIFO is always available.
VkPresentModeKHR choosePresentMode(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  std::uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, nullptr));
  std::vector<VkPresentModeKHR> modes(count);
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &count, modes.data()));
  for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), wanted) != modes.end()) return wanted;
  return VK_PRESENT_MODE_FIFO_KHR;
}

VkRenderPass createOverlayPass(VkDevice device, VkFormat format) {
  VkAttachmentDescription colour{};
  colour.format = format;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the frame copied in before
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  colour.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  std::array<VkSubpassDependency, 2> dependencies{};
  // The frame's transfer write -> the overlay's load and blend.
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[0].srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  // The overlay -> a screenshot copy (presentation needs no access mask).
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  info.attachmentCount = 1;
  info.pAttachments = &colour;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = static_cast<std::uint32_t>(dependencies.size());
  info.pDependencies = dependencies.data();
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &pass));
  return pass;
}

VkSemaphore createSemaphore(VkDevice device) {
  VkSemaphoreCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  VkSemaphore semaphore = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSemaphore(device, &info, nullptr, &semaphore));
  return semaphore;
}

}  // namespace

void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                     VkAccessFlags dstAccess) {
  compute::transitionImage(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, from, to, srcStage, srcAccess, dstStage, dstAccess);
}

Swapchain::Swapchain(compute::Context& context, VkSurfaceKHR surface, int width, int height)
    : context_(context), surface_(surface) {
  VkBool32 supported = VK_FALSE;
  VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(context.physicalDevice(), context.queueFamily(), surface, &supported));
  if (!supported)
    fail("'{}' cannot present to the window from queue family {}", context.deviceInfo().name, context.queueFamily());
  const VkSurfaceFormatKHR format = chooseFormat(context.physicalDevice(), surface);
  format_ = format.format;
  colourSpace_ = format.colorSpace;
  presentMode_ = choosePresentMode(context.physicalDevice(), surface);
  renderPass_ = createOverlayPass(context.device(), format_);

  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = context.commandPool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(context.device(), &alloc, &cmd_));
  imageAcquired_ = createSemaphore(context.device());
  VkFenceCreateInfo fenceInfo{};
  fenceInfo.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  VK_CHECK(vkCreateFence(context.device(), &fenceInfo, nullptr, &frameDone_));
  create(width, height);
}

Swapchain::~Swapchain() {
  const VkDevice device = context_.device();
  vkDeviceWaitIdle(device);
  destroyImages();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  vkDestroyFence(device, frameDone_, nullptr);
  vkDestroySemaphore(device, imageAcquired_, nullptr);
  vkFreeCommandBuffers(device, context_.commandPool(), 1, &cmd_);
  vkDestroyRenderPass(device, renderPass_, nullptr);
}

void Swapchain::destroyImages() {
  const VkDevice device = context_.device();
  for (SwapchainImage& image : images_) {
    vkDestroyFramebuffer(device, image.framebuffer, nullptr);
    vkDestroyImageView(device, image.view, nullptr);
    vkDestroySemaphore(device, image.renderComplete, nullptr);
  }
  images_.clear();
}

void Swapchain::recreate(int width, int height) {
  vkDeviceWaitIdle(context_.device());
  destroyImages();
  create(width, height);
}

void Swapchain::create(int width, int height) {
  if (width <= 0 || height <= 0) fail("window framebuffer is {}×{}; expected a positive size", width, height);
  const VkDevice device = context_.device();
  VkSurfaceCapabilitiesKHR caps{};
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(context_.physicalDevice(), surface_, &caps));
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    fail("the window surface does not allow transfers to and from its images (usage flags {:#x})",
         caps.supportedUsageFlags);
  if (caps.currentExtent.width != std::numeric_limits<std::uint32_t>::max()) {
    extent_ = caps.currentExtent;
  } else {
    extent_.width = std::clamp(static_cast<std::uint32_t>(width), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height =
        std::clamp(static_cast<std::uint32_t>(height), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  minImageCount_ = std::max(2u, caps.minImageCount);
  std::uint32_t wantImages = minImageCount_ + 1;
  if (caps.maxImageCount > 0) wantImages = std::min(wantImages, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info{};
  info.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
  info.surface = surface_;
  info.minImageCount = wantImages;
  info.imageFormat = format_;
  info.imageColorSpace = colourSpace_;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
  info.presentMode = presentMode_;
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(device, &info, nullptr, &created));
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = created;

  std::uint32_t count = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &count, nullptr));
  std::vector<VkImage> images(count);
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &count, images.data()));
  for (VkImage image : images) {
    SwapchainImage s;
    s.image = image;
    VkImageViewCreateInfo viewInfo{};
    viewInfo.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
    viewInfo.image = image;
    viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = format_;
    viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &s.view));
    VkFramebufferCreateInfo fbInfo{};
    fbInfo.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    fbInfo.renderPass = renderPass_;
    fbInfo.attachmentCount = 1;
    fbInfo.pAttachments = &s.view;
    fbInfo.width = extent_.width;
    fbInfo.height = extent_.height;
    fbInfo.layers = 1;
    VK_CHECK(vkCreateFramebuffer(device, &fbInfo, nullptr, &s.framebuffer));
    s.renderComplete = createSemaphore(device);
    images_.push_back(s);
  }
}

void Swapchain::waitForFrame() {
  if (!submitted_) return;
  VK_CHECK(vkWaitForFences(context_.device(), 1, &frameDone_, VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
  VK_CHECK(vkResetFences(context_.device(), 1, &frameDone_));
  submitted_ = false;
}

bool Swapchain::acquire(SwapchainFrame& frame) {
  waitForFrame();
  std::uint32_t index = 0;
  const VkResult acquired = vkAcquireNextImageKHR(context_.device(), swapchain_, std::numeric_limits<std::uint64_t>::max(),
                                                  imageAcquired_, VK_NULL_HANDLE, &index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) return false;
  if (acquired != VK_SUBOPTIMAL_KHR) VK_CHECK(acquired);
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
  frame.imageIndex = index;
  frame.cmd = cmd_;
  frame.image = images_[index].image;
  frame.framebuffer = images_[index].framebuffer;
  return true;
}

bool Swapchain::present(const SwapchainFrame& frame) {
  VK_CHECK(vkEndCommandBuffer(frame.cmd));
  const VkSemaphore renderComplete = images_[frame.imageIndex].renderComplete;
  // The first use of the image is the frame's transfer write.
  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &imageAcquired_;
  submit.pWaitDstStageMask = &waitStage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &frame.cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &renderComplete;
  VK_CHECK(vkQueueSubmit(context_.queue(), 1, &submit, frameDone_));
  submitted_ = true;

  VkPresentInfoKHR info{};
  info.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
  info.waitSemaphoreCount = 1;
  info.pWaitSemaphores = &renderComplete;
  info.swapchainCount = 1;
  info.pSwapchains = &swapchain_;
  info.pImageIndices = &frame.imageIndex;
  const VkResult presented = vkQueuePresentKHR(context_.queue(), &info);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) return false;
  VK_CHECK(presented);
  return true;
}

}  // namespace btf::app
