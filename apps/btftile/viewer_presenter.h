#pragma once
// The window both `btftile view` (viewer_app.h; paper §4.2 rendered live) and
// `btftile edit` (edit_app.h; paper §3.3, Fig. 7) draw into (DESIGN.md
// "Rendering"): a GLFW window, the Vulkan context with a graphics queue and the
// swapchain extension, the swapchain (viewer_swapchain.h) and the ImGui overlay
// (viewer_overlay.h), plus the host buffers a frame goes through — each frame
// the caller writes display bytes (8-bit sRGB, in the swapchain's byte order)
// into the upload buffer, present() copies them into the acquired image, the
// overlay draws on top and, when asked, the finished image is read back.
//
// Frame protocol, in this order:
//   pollEvents()         — false once the window was asked to close;
//   fitFramebuffer()     — false while minimised; rebuilds the swapchain for a
//                          new framebuffer size (generation() then changes);
//   overlay().beginFrame(), ImGui calls, then uploadBytes() and write them;
//   present(capture)     — false when the swapchain was out of date (the frame
//                          is dropped and the swapchain rebuilt).
// The presenter lives on the thread that made it (GLFW).
#include "compute/buffer.h"
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace btf::app {

class Overlay;
class Swapchain;

struct PresenterOptions {
  std::string what = "viewer";  // prefix of error messages ("viewer", "edit")
  std::string title;            // of the window
  int width = 0, height = 0;    // window client size in pixels (> 0)
  bool visible = true;          // false: a hidden window (still renders and presents)
  std::shared_ptr<compute::MessageLog> log;  // validation/driver messages; null: a new log
};

class WindowPresenter {
public:
  // Throws btf::Error when no display is set (checkDisplay), GLFW or Vulkan
  // cannot start, or the window cannot be opened. `installCallbacks` runs once
  // the window exists and before the ImGui overlay is made, so that ImGui's
  // handlers chain to the ones it sets (glfwSetKeyCallback, ...); the window's
  // user pointer is `user`.
  WindowPresenter(const PresenterOptions& options, void* user,
                  const std::function<void(GLFWwindow*)>& installCallbacks);
  ~WindowPresenter();
  WindowPresenter(const WindowPresenter&) = delete;
  WindowPresenter& operator=(const WindowPresenter&) = delete;

  // Throws btf::Error when neither DISPLAY nor WAYLAND_DISPLAY is set (a set
  // one may still name a server that cannot be reached).
  static void checkDisplay(const std::string& what);

  // Handles pending window events (callbacks run here). Returns false once
  // the window was asked to close.
  bool pollEvents();
  // Reads the framebuffer size; false when it is zero (minimised: nothing to
  // draw). Rebuilds the swapchain and buffers when it differs from theirs.
  bool fitFramebuffer();
  // Waits for the previous frame (which may still read it), then returns the
  // upload buffer: width() × height() × 4 bytes, rows top to bottom, in the
  // swapchain's byte order (bgra()).
  std::uint8_t* uploadBytes();
  // Acquires an image, copies the upload buffer into it, records the overlay
  // (which must have begun its frame) and presents; with `capture`, reads the
  // presented image back (capturedRgba). Returns false, cancelling the overlay
  // frame and rebuilding the swapchain, when it was out of date at acquire.
  bool present(bool capture);
  // Asks the window to close; pollEvents() then returns false.
  void close();
  // Asks the window system for a new client size (pixels, > 0).
  void setWindowSize(int width, int height);

  // Writes the last captured frame as a PNG (8-bit sRGB), atomically. Throws
  // btf::Error when no frame was captured.
  void writeScreenshot(const std::filesystem::path& path) const;

  GLFWwindow* window() const { return window_; }
  compute::Context& context() { return *context_; }
  const compute::Context& context() const { return *context_; }
  Overlay& overlay() { return *overlay_; }
  int width() const;   // of the swapchain images
  int height() const;
  bool bgra() const;   // the swapchain stores blue first
  // Changes whenever the swapchain is rebuilt (new size or out of date).
  std::uint64_t generation() const { return generation_; }
  // The last captured frame: capturedWidth() × capturedHeight() × 4 bytes,
  // RGBA (alpha 255), row 0 at the top; empty before the first capture.
  const std::vector<std::uint8_t>& capturedRgba() const { return captured_; }
  int capturedWidth() const { return capturedWidth_; }
  int capturedHeight() const { return capturedHeight_; }

private:
  void release();  // frees everything in dependency order; idempotent
  void rebuildSwapchain(int fbWidth, int fbHeight);
  void resizeBuffers();
  void readCapture();

  std::string what_;
  GLFWwindow* window_ = nullptr;
  bool glfwStarted_ = false;
  std::unique_ptr<compute::Context> context_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  std::unique_ptr<Swapchain> swapchain_;
  std::unique_ptr<Overlay> overlay_;
  compute::Buffer upload_;    // the frame's display bytes, host → swapchain image
  compute::Buffer readback_;  // the presented image, for screenshots
  int fbWidth_ = 0, fbHeight_ = 0;  // as last read by fitFramebuffer
  std::uint64_t generation_ = 0;
  std::vector<std::uint8_t> captured_;
  int capturedWidth_ = 0, capturedHeight_ = 0;
};

}  // namespace btf::app
