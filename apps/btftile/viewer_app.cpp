// The real-time viewer (issue #5 part 8; paper §4.2 rendered live): per-frame
// render → encode → present (the window is viewer_presenter.h), input handling
// and screenshots. See viewer_app.h.
#include "apps/btftile/viewer_app.h"

#include "apps/btftile/viewer_frame_source.h"
#include "apps/btftile/viewer_overlay.h"
#include "engine/image/image.h"
#include "engine/render/camera.h"
#include "engine/util/error.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <exception>
#include <utility>

namespace btf::app {

namespace {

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
    PresenterOptions presenterOptions;
    presenterOptions.what = "viewer";
    presenterOptions.title =
        fmt::format("btftile view — {}", data_.scene.file.empty() ? "scene" : data_.scene.file.filename().string());
    presenterOptions.width = width;
    presenterOptions.height = height;
    presenterOptions.visible = options.visible;
    presenterOptions.log = options.log;
    // Set before the overlay so ImGui's handlers chain to these.
    // GLFW calls back through C frames, which exceptions must not cross: a
    // failure in a handler is kept and rethrown by frame() after polling.
    presenter_ = std::make_unique<WindowPresenter>(presenterOptions, this, [](GLFWwindow* window) {
      glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
        if (action != GLFW_PRESS) return;
        Viewer* viewer = viewerOf(w);
        try {
          viewer->handleKey(key);
        } catch (...) {
          viewer->callbackError_ = std::current_exception();
        }
      });
      glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) { viewerOf(w)->orbit_.zoom(dy); });
    });
    source_ = std::make_unique<FrameSource>(presenter_->context(), data_, options.renderer);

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

void Viewer::checkDisplay() { WindowPresenter::checkDisplay("viewer"); }

void Viewer::release() {
  if (presenter_) vkDeviceWaitIdle(presenter_->context().device());
  source_.reset();
  presenter_.reset();
}

int Viewer::width() const { return presenter_->width(); }
int Viewer::height() const { return presenter_->height(); }

void Viewer::replan() {
  plan_ = planWithToggles(data_.scene, toggles_);
  lightsDirty_ = true;
}

void Viewer::setToggles(const EffectToggles& toggles) {
  toggles_ = toggles;
  replan();
}

void Viewer::setWindowSize(int width, int height) { presenter_->setWindowSize(width, height); }

void Viewer::handleKey(int key) {
  if (key == GLFW_KEY_ESCAPE) presenter_->close();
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
  GLFWwindow* window = presenter_->window();
  double x = 0, y = 0;
  glfwGetCursorPos(window, &x, &y);
  const bool left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  if (!left && !right) {
    dragging_ = false;
  } else if (!dragging_) {
    dragging_ = !presenter_->overlay().wantsMouse();  // a press on the panel belongs to ImGui
  } else if (right || shift) {
    dragLight(x - lastX_, y - lastY_);
  } else {
    dragCamera(x - lastX_, y - lastY_);
  }
  lastX_ = x;
  lastY_ = y;
}

bool Viewer::frame(bool capture) {
  const bool open = presenter_->pollEvents();
  if (callbackError_) std::rethrow_exception(std::exchange(callbackError_, nullptr));
  if (!open) return false;
  pollMouse();
  if (!presenter_->fitFramebuffer()) return true;  // minimised: nothing to draw into
  const auto start = std::chrono::steady_clock::now();

  presenter_->overlay().beginFrame();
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

  // uploadBytes() waits until the previous frame no longer reads the buffer.
  encodeDisplayImage(radiance, data_.scene.output, presenter_->bgra(), presenter_->uploadBytes());
  if (!presenter_->present(capture)) return true;  // out of date: rebuilt, draw the next frame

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

void Viewer::writeScreenshot(const std::filesystem::path& path) const { presenter_->writeScreenshot(path); }

}  // namespace btf::app
