#pragma once
// The real-time viewer of `btftile view scene.json` (issue #5 part 8; the
// rendering of paper §4.2, live; §5.4's point that one tile set dresses any
// mesh, so sets switch per key; DESIGN.md "Rendering"): a GLFW window with a
// Vulkan swapchain on the btftile context (viewer_presenter.h, shared with
// `btftile edit`), each frame the scene rendered by the
// frame source (viewer_frame_source.h), copied into the swapchain image, and
// the ImGui overlay on top (fps, the active plan, effect toggles, tile sets).
//
// Input: left drag orbits the camera, right drag (or shift + left drag) turns
// the first point/directional light about the scene centre, the scroll wheel
// zooms, keys 1–9 switch the active tile set of every object (instant: only
// the tile-set binding changes, viewer_controls.h), Esc closes the window.
//
// Scripted use (tests, `--frames N --screenshot out.png` under xvfb-run): the
// same calls the event handlers make are public (handleKey, dragCamera,
// dragLight, switchTileSet), and frame(capture) can read the presented image
// back. The viewer and its window live on the thread that made them (GLFW).
#include "apps/btftile/viewer_controls.h"
#include "apps/btftile/viewer_frame_source.h"
#include "apps/btftile/viewer_presenter.h"
#include "compute/context.h"
#include "engine/render/scene_data.h"

#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace btf::app {


struct ViewerOptions {
  int width = 0, height = 0;  // window size in pixels; 0: the scene's output size
  bool quiet = false;         // no summary lines on stdout
  bool visible = true;        // false: a hidden window (still renders and presents)
  FrameSourceKind renderer = FrameSourceKind::Gpu;
  bool overlay = true;        // false: no ImGui panel (screenshots show the render alone)
  // Receives validation/driver messages (the tests fail on any); null: a new log.
  std::shared_ptr<compute::MessageLog> log;
};

struct ViewerStats {
  std::int64_t frames = 0;        // presented
  double seconds = 0;             // wall clock over those frames
  double sourceSeconds = 0;       // of which in the frame source
  double prepareSeconds = 0;      // of which preparing lights (after plan, light or tile-set changes)
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

class Viewer {
public:
  // Opens the window (GLFW needs a display: DISPLAY or WAYLAND_DISPLAY, e.g.
  // from xvfb-run) and the Vulkan context with a graphics queue and the
  // swapchain extension. Throws btf::Error saying what is missing.
  Viewer(engine::SceneData data, const ViewerOptions& options);
  // Throws the constructor's "no display" error early (before a scene is
  // loaded); a set DISPLAY may still name a server that cannot be reached.
  static void checkDisplay();
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // Handles pending window events, renders and presents one frame. With
  // `capture`, the presented image (overlay included) is read back for
  // writeScreenshot. Returns false once the window was asked to close.
  bool frame(bool capture = false);
  // frame() until the window closes, or `frames` times when frames > 0
  // (capturing the last one when `screenshot` is not empty, which is then
  // written there). Prints a summary line unless quiet.
  void run(int frames, const std::filesystem::path& screenshot = {});
  // Writes the last captured frame as an image (PNG: 8-bit sRGB), atomically.
  // Throws btf::Error when no frame was captured.
  void writeScreenshot(const std::filesystem::path& path) const;

  // What the GLFW key callback does (GLFW key codes): '1'..'9' switch the
  // tile set, Esc closes. Other keys are ignored.
  void handleKey(int key);
  void switchTileSet(int set);  // 0-based; a set no object has is ignored
  void dragCamera(double dxPixels, double dyPixels);
  void dragLight(double dxPixels, double dyPixels);
  void setToggles(const EffectToggles& toggles);  // plans again
  // Asks the window system for a new client size (pixels); the swapchain
  // follows on the next frame that sees the new framebuffer size.
  void setWindowSize(int width, int height);

  const engine::SceneData& sceneData() const { return data_; }
  const engine::RenderPlan& plan() const { return plan_; }
  const EffectToggles& toggles() const { return toggles_; }
  const OrbitCamera& camera() const { return orbit_; }
  const ViewerStats& stats() const { return stats_; }
  int width() const;   // of the swapchain images
  int height() const;
  // The last captured frame: capturedWidth() × capturedHeight() × 4 bytes,
  // RGBA (alpha 255), row 0 at the top; empty before the first capture.
  const std::vector<std::uint8_t>& capturedRgba() const { return presenter_->capturedRgba(); }
  int capturedWidth() const { return presenter_->capturedWidth(); }
  int capturedHeight() const { return presenter_->capturedHeight(); }
  const compute::Context& context() const { return presenter_->context(); }

private:
  void release();  // frees the frame source, then the window; idempotent
  void pollMouse();
  void replan();

  engine::SceneData data_;
  ViewerOptions options_;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();  // bounding-box centre of the scene
  OrbitCamera orbit_;
  EffectToggles toggles_;
  engine::RenderPlan plan_;
  engine::PreparedLights lights_;
  bool lightsDirty_ = true;
  int lightToDrag_ = -1;

  std::unique_ptr<WindowPresenter> presenter_;  // window, Vulkan context, swapchain, overlay
  std::unique_ptr<FrameSource> source_;          // uses presenter_'s context

  double lastX_ = 0, lastY_ = 0;
  bool dragging_ = false;
  double panelFps_ = 0, lastSourceSeconds_ = 0;
  std::chrono::steady_clock::time_point fpsWindowStart_{};
  std::int64_t fpsWindowFrames_ = 0;
  ViewerStats stats_;
  std::exception_ptr callbackError_;  // from a GLFW callback, rethrown by frame()
  std::vector<std::string> lightNames_, tileSetNames_;
};

}  // namespace btf::app
