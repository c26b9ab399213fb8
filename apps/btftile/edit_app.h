#pragma once
// The window of `btftile edit` (issue #7 part 4; paper §3.3, Fig. 7): a GLFW
// window with a Vulkan swapchain and the ImGui overlay, the one `btftile view`
// presents with (viewer_presenter.h); each frame is ONE CPU-composited
// image (edit_layout.h: exemplar left, tile set right), tone-mapped and
// sRGB-encoded as the viewer encodes its frames (encodeDisplayImage), copied
// into the swapchain image, with the editor's panel drawn on top: light and
// view sliders, tools, feature list, graph-cut seeds, colour tuning, Undo,
// Redo, Re-synthesize, Save and the last re-synthesis report.
//
// Pointer events outside the panel go to EditInput; Ctrl+Z undoes, Ctrl+Y
// (or Ctrl+Shift+Z) redoes, Esc closes. Scripts (edit_script.h) drive the
// same objects through the EditScriptTarget interface.
#include "apps/btftile/edit_input.h"
#include "apps/btftile/edit_layout.h"
#include "apps/btftile/edit_model.h"
#include "apps/btftile/edit_script.h"
#include "apps/btftile/viewer_presenter.h"
#include "compute/context.h"
#include "engine/render/scene.h"

#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace btf::app {

struct EditAppOptions {
  int width = 1180, height = 620;  // window pixels
  int panelWidth = 360;            // the panel column at the right
  bool visible = true;
  bool overlay = true;             // false: no panel drawn (the composite alone)
  engine::SceneOutput display;     // tone map and exposure of the frames
  std::filesystem::path screenshots;  // folder of `screenshot NAME` ("": the working folder)
  bool quiet = false;
  std::shared_ptr<compute::MessageLog> log;  // validation/driver messages; null: a new log
};

class EditApp final : public EditScriptTarget {
public:
  // Opens the window (needs a display: run under `xvfb-run -a` without one)
  // and the Vulkan context. Throws btf::Error saying what is missing.
  EditApp(EditModel& model, const EditAppOptions& options);
  ~EditApp() override;
  EditApp(const EditApp&) = delete;
  EditApp& operator=(const EditApp&) = delete;

  // Handles window events, draws and presents one frame (read back when
  // `capture`). Returns false once the window was asked to close.
  bool frame(bool capture = false);
  // Frames until the window closes, or `frames` of them when > 0.
  void run(int frames);
  void handleKey(int key, int mods);  // GLFW key and modifier codes

  // EditScriptTarget
  EditModel& model() override { return model_; }
  EditInput& input() override { return input_; }
  const EditLayout& layout() const override { return *layout_; }
  void present(int frames) override;
  void screenshot(const std::string& name) override;
  void close() override;

  // The last captured frame: RGBA bytes, row 0 at the top.
  const std::vector<std::uint8_t>& capturedRgba() const { return presenter_->capturedRgba(); }
  int capturedWidth() const { return presenter_->capturedWidth(); }
  int capturedHeight() const { return presenter_->capturedHeight(); }
  void writeScreenshot(const std::filesystem::path& path) const { presenter_->writeScreenshot(path); }  // PNG, atomic
  const compute::Context& context() const { return presenter_->context(); }

private:
  void pollMouse();
  void drawPanel();
  void compose();
  void rebuildLayout();  // for the swapchain's current size

  EditModel& model_;
  EditAppOptions options_;
  EditInput input_;
  std::optional<EditLayout> layout_;
  std::unique_ptr<WindowPresenter> presenter_;  // window, Vulkan context, swapchain, overlay
  std::uint64_t layoutGeneration_ = 0;          // the presenter's generation layout_ was made for
  std::vector<std::uint8_t> display_;           // the encoded composite
  std::uint64_t composedRevision_ = ~0ULL;
  bool composedDragging_ = false;
  bool mouseDown_ = false, mouseOurs_ = false;
  float hue_ = 0, saturation_ = 1, threshold_ = 0.15f, smoothness_ = 2;
  bool tuning_ = false;  // a tuning slider is held (previewing)
  std::exception_ptr callbackError_;
};

}  // namespace btf::app
