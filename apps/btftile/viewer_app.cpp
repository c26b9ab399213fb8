// The real-time viewer (issue #5 part 8; paper §4.2 rendered live): window, Vulkan
// swapchain, per-frame render → copy → overlay → present, input handling and
// screenshots. See viewer_app.h.
#include "apps/btftile/viewer_app.h"

#include "apps/btftile/viewer_frame_source.h"
#include "apps/btftile/viewer_overlay.h"
#include "apps/btftile/viewer_swapchain.h"
#include "compute/buffer.h"
#include "compute/commands.h"
#include "compute/vk_check.h"
#include "engine/image/image.h"
#include "engine/render/camera.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <exception>
#include <utility>

namespace btf::app {

struct Viewer::Buffers {
  compute::Buffer upload;    // the frame's display bytes, host → swapchain image
  compute::Buffer readback;  // the presented image, for screenshots
};

namespace {

std::string glfwErrorText() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  return code == GLFW_NO_ERROR ? std::string("no GLFW error") : fmt::format("{} (GLFW error {:#x})",
                                                                            description ? description : "?", code);
}

Viewer* viewerOf(GLFWwindow* window) { return static_cast<Viewer*>(glfwGetWindowUserPointer(window)); }

std::string lightName(const engine::SceneLight& light, std::size_t index) {
  std::string name = fmt::format("{} {}", index, engine::lightTypeName(light.type));
  if (light.type == engine::LightType::Environment)
    name += light.builtinSky ? " (sky)" : fmt::format(" ({})", light.map.filename().string());
  return name;
}

}  // namespace

Viewer::Viewer(engine::SceneData data, const ViewerOptions& options) : data_(std::move(data)), options_(options) {
  try {
    if (data_.objects.empty() || data_.mesh.positions.empty()) fail("viewer: the scene has no geometry");
    const int width = options.width > 0 ? options.width : data_.scene.output.width;
    const int height = options.height > 0 ? options.height : data_.scene.output.height;
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
      fail("viewer: window size {}×{} is outside 1..16384", width, height);
    checkDisplay();
    if (!glfwInit()) fail("viewer: GLFW could not start: {}", glfwErrorText());
    glfwStarted_ = true;
    if (!glfwVulkanSupported()) fail("viewer: GLFW finds no Vulkan loader or no window-system support in it");

    compute::ContextOptions contextOptions;
    contextOptions.log = options.log;
    contextOptions.graphics = true;
    std::uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    if (!extensions) fail("viewer: the Vulkan driver cannot present to windows: {}", glfwErrorText());
    for (std::uint32_t i = 0; i < extensionCount; ++i) contextOptions.instanceExtensions.emplace_back(extensions[i]);
    contextOptions.deviceExtensions.emplace_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    compute::Result<std::unique_ptr<compute::Context>> created = compute::Context::create(contextOptions);
    if (!created) fail("viewer: no Vulkan device for the window: {}", created.error());
    context_ = std::move(created).value();

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    const std::string title =
        fmt::format("btftile view — {}", data_.scene.file.empty() ? "scene" : data_.scene.file.filename().string());
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) fail("viewer: could not open a {}×{} window: {}", width, height, glfwErrorText());
    glfwSetWindowUserPointer(window_, this);
    // Set before the overlay so ImGui's handlers chain to these.
    // GLFW calls back through C frames, which exceptions must not cross: a
    // failure in a handler is kept and rethrown by frame() after polling.
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
      if (action != GLFW_PRESS) return;
      Viewer* viewer = viewerOf(w);
      try {
        viewer->handleKey(key);
      } catch (...) {
        viewer->callbackError_ = std::current_exception();
      }
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { viewerOf(w)->orbit_.zoom(dy); });
    VK_CHECK(glfwCreateWindowSurface(context_->instance(), window_, nullptr, &surface_));

    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    swapchain_ = std::make_unique<Swapchain>(*context_, surface_, fbWidth, fbHeight);
    overlay_ = std::make_unique<Overlay>(*context_, window_, *swapchain_);
    source_ = std::make_unique<FrameSource>(*context_, data_, options.renderer);
    buffers_ = std::make_unique<Buffers>();
    resizeBuffers();

    Eigen::Vector3d lo = data_.mesh.positions.front(), hi = lo;
    for (const Eigen::Vector3d& p : data_.mesh.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    centre_ = 0.5 * (lo + hi);
    const engine::CameraView initial =
        engine::makeCameraView(data_.scene.camera, data_.mesh.positions, width, height);
    orbit_ = OrbitCamera::fromView(initial, centre_);
    toggles_ = EffectToggles::fromScene(data_.scene);
    lightToDrag_ = draggableLight(data_.scene);
    for (std::size_t i = 0; i < data_.scene.lights.size(); ++i)
      lightNames_.push_back(lightName(data_.scene.lights[i], i));
    for (std::size_t i = 0; i < data_.scene.objects.size(); ++i)
      if (data_.scene.objects[i].tileSets.size() > tileSetNames_.size()) {
        tileSetNames_.clear();
        for (const std::filesystem::path& p : data_.scene.objects[i].tileSets)
          tileSetNames_.push_back(p.filename().string());
      }
    replan();
    fpsWindowStart_ = std::chrono::steady_clock::now();
  } catch (...) {
    release();
    throw;
  }
}

Viewer::~Viewer() { release(); }

void Viewer::checkDisplay() {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    fail("viewer: no display (DISPLAY and WAYLAND_DISPLAY are unset); run under `xvfb-run -a`");
}

void Viewer::release() {
  if (context_) vkDeviceWaitIdle(context_->device());
  overlay_.reset();
  source_.reset();
  if (buffers_) {
    compute::destroyBuffer(*context_, buffers_->upload);
    compute::destroyBuffer(*context_, buffers_->readback);
    buffers_.reset();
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

int Viewer::width() const { return static_cast<int>(swapchain_->extent().width); }
int Viewer::height() const { return static_cast<int>(swapchain_->extent().height); }

void Viewer::resizeBuffers() {
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(width()) * height() * 4;
  if (buffers_->upload.size == bytes) return;
  compute::destroyBuffer(*context_, buffers_->upload);
  compute::destroyBuffer(*context_, buffers_->readback);
  buffers_->upload = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Upload);
  buffers_->readback = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Readback);
}

void Viewer::rebuildSwapchain(int fbWidth, int fbHeight) {
  swapchain_->recreate(fbWidth, fbHeight);
  overlay_->setMinImageCount(swapchain_->minImageCount());
  resizeBuffers();
}

void Viewer::replan() {
  plan_ = planWithToggles(data_.scene, toggles_);
  lightsDirty_ = true;
}

void Viewer::setToggles(const EffectToggles& toggles) {
  toggles_ = toggles;
  replan();
}

void Viewer::setWindowSize(int width, int height) {
  if (width <= 0 || height <= 0) fail("viewer: window size {}×{} must be positive", width, height);
  glfwSetWindowSize(window_, width, height);
}

void Viewer::handleKey(int key) {
  if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window_, GLFW_TRUE);
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) switchTileSet(key - GLFW_KEY_1);
}

void Viewer::switchTileSet(int set) {
  // Per-vertex SH lighting depends on the active set's light bands.
  if (app::switchTileSet(data_, set) > 0) lightsDirty_ = true;
}

void Viewer::dragCamera(double dxPixels, double dyPixels) { orbit_.drag(dxPixels, dyPixels); }

void Viewer::dragLight(double dxPixels, double dyPixels) {
  if (lightToDrag_ < 0) return;
  app::dragLight(data_.scene, lightToDrag_, centre_, dxPixels, dyPixels);
  lightsDirty_ = true;
}

void Viewer::pollMouse() {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  if (!left && !right) {
    dragging_ = false;
  } else if (!dragging_) {
    dragging_ = !overlay_->wantsMouse();  // a press on the panel belongs to ImGui
  } else if (right || shift) {
    dragLight(x - lastX_, y - lastY_);
  } else {
    dragCamera(x - lastX_, y - lastY_);
  }
  lastX_ = x;
  lastY_ = y;
}

bool Viewer::frame(bool capture) {
  glfwPollEvents();
  if (callbackError_) std::rethrow_exception(std::exchange(callbackError_, nullptr));
  if (glfwWindowShouldClose(window_)) return false;
  pollMouse();
  int fbWidth = 0, fbHeight = 0;
  glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
  if (fbWidth == 0 || fbHeight == 0) return true;  // minimised: nothing to draw into
  if (static_cast<std::uint32_t>(fbWidth) != swapchain_->extent().width ||
      static_cast<std::uint32_t>(fbHeight) != swapchain_->extent().height) {
    rebuildSwapchain(fbWidth, fbHeight);
  }
  const auto start = std::chrono::steady_clock::now();

  overlay_->beginFrame();
  PanelModel model;
  model.fps = panelFps_;
  model.frameSeconds = lastSourceSeconds_;
  model.frameSource = source_->name();
  model.plan = plan_.explain();
  model.lastFrame = stats_.frames > 0 ? source_->lastStats().summary(plan_) : std::string();
  model.lightNames = lightNames_;
  model.toggles = &toggles_;
  model.tileSets = tileSetNames_;
  model.activeTileSet = data_.objects.front().activeTileSet;
  const PanelChanges changes = options_.overlay ? drawPanel(model) : PanelChanges{};
  if (changes.toggles) replan();
  if (changes.tileSet >= 0) switchTileSet(changes.tileSet);

  if (lightsDirty_) {
    const auto prepareStart = std::chrono::steady_clock::now();
    engine::RenderStats prepareStats;
    lights_ = engine::prepareLights(data_, plan_, prepareStats);
    lightsDirty_ = false;
    stats_.prepareSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - prepareStart).count();
  }
  const engine::CameraView view =
      engine::makeCameraView(orbit_.sceneCamera(), data_.mesh.positions, width(), height());
  const auto sourceStart = std::chrono::steady_clock::now();
  const engine::Image radiance = source_->render({data_, plan_, lights_, view});
  lastSourceSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - sourceStart).count();
  if (radiance.width != width() || radiance.height != height())
    fail("viewer: the frame source '{}' returned {}×{} pixels for a {}×{} window", source_->name(), radiance.width,
         radiance.height, width(), height());

  swapchain_->waitForFrame();  // the previous frame no longer reads the upload buffer
  encodeDisplayImage(radiance, data_.scene.output, swapchain_->bgra(), static_cast<std::uint8_t*>(buffers_->upload.data));
  SwapchainFrame f;
  if (!swapchain_->acquire(f)) {  // out of date: rebuild, draw the next frame
    overlay_->cancelFrame();
    rebuildSwapchain(fbWidth, fbHeight);
    return true;
  }
  const VkExtent2D extent = swapchain_->extent();
  transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyBufferToImage(f.cmd, buffers_->upload.buffer, f.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  overlay_->record(f.cmd, f.framebuffer, extent);  // leaves the image in PRESENT_SRC_KHR
  if (capture) {
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffers_->readback.buffer, 1, &region);
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    compute::hostReadBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  }
  const bool current = swapchain_->present(f);
  if (capture) {
    swapchain_->waitForFrame();
    const std::size_t pixels = static_cast<std::size_t>(extent.width) * extent.height;
    captured_.resize(pixels * 4);
    const auto* bytes = static_cast<const std::uint8_t*>(buffers_->readback.data);
    const bool bgra = swapchain_->bgra();
    for (std::size_t p = 0; p < pixels; ++p) {
      captured_[4 * p + 0] = bytes[4 * p + (bgra ? 2 : 0)];
      captured_[4 * p + 1] = bytes[4 * p + 1];
      captured_[4 * p + 2] = bytes[4 * p + (bgra ? 0 : 2)];
      captured_[4 * p + 3] = bytes[4 * p + 3];
    }
    capturedWidth_ = static_cast<int>(extent.width);
    capturedHeight_ = static_cast<int>(extent.height);
  }
  if (!current) {
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    if (fbWidth > 0 && fbHeight > 0) rebuildSwapchain(fbWidth, fbHeight);
  }

  const auto end = std::chrono::steady_clock::now();
  ++stats_.frames;
  stats_.seconds += std::chrono::duration<double>(end - start).count();
  stats_.sourceSeconds += lastSourceSeconds_;
  ++fpsWindowFrames_;
  const double window = std::chrono::duration<double>(end - fpsWindowStart_).count();
  if (window >= 0.5) {
    panelFps_ = fpsWindowFrames_ / window;
    fpsWindowFrames_ = 0;
    fpsWindowStart_ = end;
  }
  return true;
}

void Viewer::run(int frames, const std::filesystem::path& screenshot) {
  for (int i = 0; frames <= 0 || i < frames; ++i) {
    const bool last = frames > 0 && i + 1 == frames;
    if (!frame(last && !screenshot.empty())) break;
  }
  if (!screenshot.empty()) writeScreenshot(screenshot);
  if (options_.quiet) return;
  const double perFrame = stats_.frames > 0 ? 1000.0 / stats_.frames : 0.0;
  fmt::print("view: {} frames at {}×{} in {:.2f} s: {:.2f} fps; per frame {:.1f} ms in the {}, {:.1f} ms preparing "
             "lights, {:.1f} ms window, copy and overlay\n",
             stats_.frames, width(), height(), stats_.seconds, stats_.fps(), perFrame * stats_.sourceSeconds,
             source_->name(), perFrame * stats_.prepareSeconds,
             perFrame * (stats_.seconds - stats_.sourceSeconds - stats_.prepareSeconds));
  if (stats_.frames > 0 && options_.renderer != FrameSourceKind::Preview)
    fmt::print("last frame:\n{}", source_->lastStats().summary(plan_));
}

void Viewer::writeScreenshot(const std::filesystem::path& path) const {
  if (captured_.empty()) fail("viewer: {}: no frame was captured to write", path.string());
  engine::Image image(capturedWidth_, capturedHeight_);
  const std::array<float, 256>& decode = engine::srgbDecodeTable();
  const std::size_t pixels = static_cast<std::size_t>(capturedWidth_) * capturedHeight_;
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t c = 0; c < 3; ++c) image.rgb[3 * p + c] = decode[captured_[4 * p + c]];
  engine::writeImage(path, image);  // atomic; 8-bit formats re-encode the same codes
}

}  // namespace btf::app
