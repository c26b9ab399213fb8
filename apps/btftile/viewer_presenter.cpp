// The window of `btftile view` and `btftile edit` (paper §4.2 live, §3.3 Fig. 7):
// GLFW window, Vulkan context and swapchain, ImGui overlay, and the per-frame
// upload → copy → overlay → present → read-back. See viewer_presenter.h.
#include "apps/btftile/viewer_presenter.h"

#include "apps/btftile/viewer_overlay.h"
#include "apps/btftile/viewer_swapchain.h"
#include "compute/commands.h"
#include "compute/vk_check.h"
#include "engine/image/image.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <cstdlib>
#include <utility>

namespace btf::app {

namespace {

std::string glfwErrorText() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  return code == GLFW_NO_ERROR ? std::string("no GLFW error")
                               : fmt::format("{} (GLFW error {:#x})", description ? description : "?", code);
}

}  // namespace

WindowPresenter::WindowPresenter(const PresenterOptions& options, void* user,
                                 const std::function<void(GLFWwindow*)>& installCallbacks)
    : what_(options.what) {
  try {
    checkDisplay(what_);
    if (!glfwInit()) fail("{}: GLFW could not start: {}", what_, glfwErrorText());
    glfwStarted_ = true;
    if (!glfwVulkanSupported()) fail("{}: GLFW finds no Vulkan loader or no window-system support in it", what_);

    compute::ContextOptions contextOptions;
    contextOptions.log = options.log;
    contextOptions.graphics = true;
    std::uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    if (!extensions) fail("{}: the Vulkan driver cannot present to windows: {}", what_, glfwErrorText());
    for (std::uint32_t i = 0; i < extensionCount; ++i) contextOptions.instanceExtensions.emplace_back(extensions[i]);
    contextOptions.deviceExtensions.emplace_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    compute::Result<std::unique_ptr<compute::Context>> created = compute::Context::create(contextOptions);
    if (!created) fail("{}: no Vulkan device for the window: {}", what_, created.error());
    context_ = std::move(created).value();

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window_)
      fail("{}: could not open a {}×{} window: {}", what_, options.width, options.height, glfwErrorText());
    glfwSetWindowUserPointer(window_, user);
    if (installCallbacks) installCallbacks(window_);
    VK_CHECK(glfwCreateWindowSurface(context_->instance(), window_, nullptr, &surface_));

    glfwGetFramebufferSize(window_, &fbWidth_, &fbHeight_);
    swapchain_ = std::make_unique<Swapchain>(*context_, surface_, fbWidth_, fbHeight_);
    overlay_ = std::make_unique<Overlay>(*context_, window_, *swapchain_);
    resizeBuffers();
  } catch (...) {
    release();
    throw;
  }
}

WindowPresenter::~WindowPresenter() { release(); }

void WindowPresenter::checkDisplay(const std::string& what) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    fail("{}: no display (DISPLAY and WAYLAND_DISPLAY are unset); run under `xvfb-run -a`", what);
}

void WindowPresenter::release() {
  if (context_) vkDeviceWaitIdle(context_->device());
  overlay_.reset();
  if (context_) {
    compute::destroyBuffer(*context_, upload_);
    compute::destroyBuffer(*context_, readback_);
  }
  swapchain_.reset();
  if (surface_) vkDestroySurfaceKHR(context_->instance(), surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
  context_.reset();
  if (window_) glfwDestroyWindow(window_);
  window_ = nullptr;
  if (glfwStarted_) glfwTerminate();
  glfwStarted_ = false;
}

int WindowPresenter::width() const { return static_cast<int>(swapchain_->extent().width); }
int WindowPresenter::height() const { return static_cast<int>(swapchain_->extent().height); }
bool WindowPresenter::bgra() const { return swapchain_->bgra(); }

void WindowPresenter::resizeBuffers() {
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(width()) * height() * 4;
  if (upload_.size == bytes) return;
  vkDeviceWaitIdle(context_->device());  // no frame may still read or write the old ones
  compute::destroyBuffer(*context_, upload_);
  compute::destroyBuffer(*context_, readback_);
  upload_ = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Upload);
  readback_ = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Readback);
}

void WindowPresenter::rebuildSwapchain(int fbWidth, int fbHeight) {
  swapchain_->recreate(fbWidth, fbHeight);
  overlay_->setMinImageCount(swapchain_->minImageCount());
  resizeBuffers();
  ++generation_;
}

bool WindowPresenter::pollEvents() {
  glfwPollEvents();
  return !glfwWindowShouldClose(window_);
}

bool WindowPresenter::fitFramebuffer() {
  glfwGetFramebufferSize(window_, &fbWidth_, &fbHeight_);
  if (fbWidth_ == 0 || fbHeight_ == 0) return false;
  if (fbWidth_ != width() || fbHeight_ != height()) rebuildSwapchain(fbWidth_, fbHeight_);
  return true;
}

void WindowPresenter::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void WindowPresenter::setWindowSize(int width, int height) {
  if (width <= 0 || height <= 0) fail("{}: window size {}×{} must be positive", what_, width, height);
  glfwSetWindowSize(window_, width, height);
}

std::uint8_t* WindowPresenter::uploadBytes() {
  swapchain_->waitForFrame();
  return static_cast<std::uint8_t*>(upload_.data);
}

bool WindowPresenter::present(bool capture) {
  SwapchainFrame f;
  if (!swapchain_->acquire(f)) {  // out of date: rebuild, draw the next frame
    overlay_->cancelFrame();
    rebuildSwapchain(fbWidth_, fbHeight_);
    return false;
  }
  const VkExtent2D extent = swapchain_->extent();
  transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyBufferToImage(f.cmd, upload_.buffer, f.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  overlay_->record(f.cmd, f.framebuffer, extent);  // leaves the image in PRESENT_SRC_KHR
  if (capture) {
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer, 1, &region);
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    compute::hostReadBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  }
  const bool current = swapchain_->present(f);
  if (capture) readCapture();
  if (!current) {
    glfwGetFramebufferSize(window_, &fbWidth_, &fbHeight_);
    if (fbWidth_ > 0 && fbHeight_ > 0) rebuildSwapchain(fbWidth_, fbHeight_);
  }
  return true;
}

void WindowPresenter::readCapture() {
  swapchain_->waitForFrame();
  const std::size_t pixels = static_cast<std::size_t>(width()) * height();
  captured_.resize(pixels * 4);
  const auto* bytes = static_cast<const std::uint8_t*>(readback_.data);
  const bool blueFirst = bgra();
  for (std::size_t p = 0; p < pixels; ++p) {
    captured_[4 * p + 0] = bytes[4 * p + (blueFirst ? 2 : 0)];
    captured_[4 * p + 1] = bytes[4 * p + 1];
    captured_[4 * p + 2] = bytes[4 * p + (blueFirst ? 0 : 2)];
    captured_[4 * p + 3] = 255;
  }
  capturedWidth_ = width();
  capturedHeight_ = height();
}

void WindowPresenter::writeScreenshot(const std::filesystem::path& path) const {
  if (captured_.empty()) fail("{}: {}: no frame was captured to write", what_, path.string());
  engine::Image image(capturedWidth_, capturedHeight_);
  const std::array<float, 256>& decode = engine::srgbDecodeTable();
  const std::size_t pixels = static_cast<std::size_t>(capturedWidth_) * capturedHeight_;
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t c = 0; c < 3; ++c) image.rgb[3 * p + c] = decode[captured_[4 * p + c]];
  engine::writeImage(path, image);  // atomic; 8-bit formats re-encode the same codes
}

}  // namespace btf::app
