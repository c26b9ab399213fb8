// The window of `btftile edit`: the viewer's presenter (GLFW + Vulkan swapchain +
// ImGui overlay) showing the editor's panel over one CPU-composited frame
// (issue #7 part 4; paper §3.3, Fig. 7). See edit_app.h.
#include "apps/btftile/edit_app.h"

#include "apps/btftile/viewer_frame_source.h"
#include "apps/btftile/viewer_overlay.h"
#include "engine/edit/segmentation.h"
#include "engine/image/image.h"
#include "engine/util/error.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <utility>

namespace btf::app {

namespace {

EditApp* appOf(GLFWwindow* window) { return static_cast<EditApp*>(glfwGetWindowUserPointer(window)); }

}  // namespace

EditApp::EditApp(EditModel& model, const EditAppOptions& options)
    : model_(model), options_(options), input_(model) {
  PresenterOptions presenterOptions;
  presenterOptions.what = "edit";
  presenterOptions.title = fmt::format("btftile edit — {}", model.options().exemplarPath.filename().string());
  presenterOptions.width = options.width;
  presenterOptions.height = options.height;
  presenterOptions.visible = options.visible;
  presenterOptions.log = options.log;
  // Set before the overlay so ImGui's handlers chain to it. Exceptions must
  // not cross GLFW's C frames: kept and rethrown by frame().
  presenter_ = std::make_unique<WindowPresenter>(presenterOptions, this, [](GLFWwindow* window) {
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
      if (action != GLFW_PRESS) return;
      EditApp* app = appOf(w);
      try {
        if (!ImGui::GetCurrentContext() || !ImGui::GetIO().WantTextInput) app->handleKey(key, mods);
      } catch (...) {
        app->callbackError_ = std::current_exception();
      }
    });
  });
  rebuildLayout();
  hue_ = static_cast<float>(model.document().tuning().hueDegrees);
  saturation_ = static_cast<float>(model.document().tuning().saturation);
}

EditApp::~EditApp() = default;

void EditApp::rebuildLayout() {
  const int width = presenter_->width(), height = presenter_->height();
  const engine::TileSynthesisOptions& o = model_.options().synthesis;
  layout_.emplace(width, height, model_.exemplarWidth(), model_.exemplarHeight(), o.set, o.colours, o.tileSize,
                  o.edgeHeight, options_.overlay ? std::min(options_.panelWidth, width / 2) : 0);
  layoutGeneration_ = presenter_->generation();
  composedRevision_ = ~0ULL;  // recompose at the new size
}

void EditApp::handleKey(int key, int mods) {
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
  if (key == GLFW_KEY_ESCAPE) close();
  if (ctrl && key == GLFW_KEY_Z) shift ? model_.redo() : model_.undo();
  if (ctrl && key == GLFW_KEY_Y) model_.redo();
}

void EditApp::close() { presenter_->close(); }

void EditApp::pollMouse() {
  double x = 0, y = 0;
  glfwGetCursorPos(presenter_->window(), &x, &y);
  const bool down = glfwGetMouseButton(presenter_->window(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (down && !mouseDown_) {
    // A press on the panel belongs to ImGui; one on the images, and the whole
    // drag that follows (also over the panel), to the editor.
    mouseOurs_ = !(options_.overlay && presenter_->overlay().wantsMouse()) && !layout_->panelRect().contains(x, y);
    if (mouseOurs_) input_.press(*layout_, x, y);
  } else if (down && mouseOurs_) {
    if (x != input_.pointerX() || y != input_.pointerY()) input_.move(*layout_, x, y);
  } else if (!down && mouseDown_ && mouseOurs_) {
    input_.release(*layout_, x, y);
    mouseOurs_ = false;
  }
  mouseDown_ = down;
}

void EditApp::compose() {
  // An undo during a drag may have removed the dragged feature: no ghost then.
  const bool dragging = input_.dragging() && input_.draggedFeature() <
                                                 static_cast<int>(model_.document().constraints().features.size());
  if (model_.revision() == composedRevision_ && !dragging && !composedDragging_) return;
  EditScene scene;
  scene.exemplar = &model_.exemplarView();
  scene.tiles = &model_.tileViews();
  scene.features = &model_.document().constraints().features;
  scene.selectedFeature = model_.selected();
  scene.foregroundSeeds = model_.seeds(true);
  scene.backgroundSeeds = model_.seeds(false);
  if (dragging) {
    scene.dragged = &(*scene.features)[static_cast<std::size_t>(input_.draggedFeature())];
    scene.pointerX = input_.pointerX();
    scene.pointerY = input_.pointerY();
    scene.grabX = input_.grabX();
    scene.grabY = input_.grabY();
    scene.hover = input_.hover();
  }
  const engine::Image image = composeEditFrame(*layout_, scene);
  display_.resize(static_cast<std::size_t>(image.width) * image.height * 4);
  encodeDisplayImage(image, options_.display, presenter_->bgra(), display_.data());
  composedRevision_ = model_.revision();
  composedDragging_ = dragging;
}

bool EditApp::frame(bool capture) {
  const bool open = presenter_->pollEvents();
  if (callbackError_) std::rethrow_exception(std::exchange(callbackError_, nullptr));
  if (!open) return false;
  if (!presenter_->fitFramebuffer()) return true;  // minimised
  if (presenter_->generation() != layoutGeneration_) rebuildLayout();
  pollMouse();
  presenter_->overlay().beginFrame();
  if (options_.overlay) drawPanel();
  compose();
  // uploadBytes() waits until the previous frame no longer reads the buffer.
  std::memcpy(presenter_->uploadBytes(), display_.data(), display_.size());
  presenter_->present(capture);  // out of date: rebuilt, the next frame relayouts
  return true;
}

void EditApp::run(int frames) {
  for (int i = 0; frames <= 0 || i < frames; ++i)
    if (!frame()) break;
}

void EditApp::present(int frames) {
  for (int i = 0; i < frames; ++i) frame();
}

void EditApp::screenshot(const std::string& name) {
  // Two frames: ImGui lays out auto-sized widgets on the first.
  frame();
  frame(true);
  const std::filesystem::path path = options_.screenshots / (name + ".png");
  writeScreenshot(path);
  if (!options_.quiet) fmt::print("screenshot: {} ({}×{})\n", path.string(), capturedWidth(), capturedHeight());
}

void EditApp::drawPanel() {
  const EditRect& panel = layout_->panelRect();
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(panel.x), 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(panel.width), static_cast<float>(panel.height)), ImGuiCond_Always);
  ImGui::Begin("btftile edit", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  auto guarded = [this](auto&& action) {
    try {
      action();
    } catch (const Error& e) {
      model_.setStatus(e.what());
    }
  };
  const engine::TileSynthesisOptions& o = model_.options().synthesis;
  ImGui::Text("%s %dx%d -> %s, w %d, h %d", model_.options().exemplarPath.filename().string().c_str(),
              model_.exemplarWidth(), model_.exemplarHeight(), engine::tileSetName(o.set), o.tileSize, o.edgeHeight);

  if (ImGui::CollapsingHeader("Light and view", ImGuiTreeNodeFlags_DefaultOpen)) {
    float light[2] = {static_cast<float>(model_.light()[0]), static_cast<float>(model_.light()[1])};
    float view[2] = {static_cast<float>(model_.view()[0]), static_cast<float>(model_.view()[1])};
    if (ImGui::SliderFloat("light theta", &light[0], 0, 89) | ImGui::SliderFloat("light phi", &light[1], -180, 180))
      model_.setLight(light[0], light[1]);
    if (ImGui::SliderFloat("view theta", &view[0], 0, 89) | ImGui::SliderFloat("view phi", &view[1], -180, 180))
      model_.setView(view[0], view[1]);
  }
  if (ImGui::CollapsingHeader("Segmentation", ImGuiTreeNodeFlags_DefaultOpen)) {
    int tool = static_cast<int>(input_.tool);
    ImGui::RadioButton("drag", &tool, 0);
    ImGui::SameLine();
    ImGui::RadioButton("flood fill", &tool, 1);
    ImGui::SameLine();
    ImGui::RadioButton("fg seeds", &tool, 2);
    ImGui::SameLine();
    ImGui::RadioButton("bg seeds", &tool, 3);
    input_.tool = static_cast<EditTool>(tool);
    threshold_ = static_cast<float>(input_.threshold);
    if (ImGui::SliderFloat("threshold", &threshold_, 0, 1)) input_.threshold = threshold_;
    ImGui::SliderFloat("smoothness", &smoothness_, 0, 10);
    ImGui::Text("seeds: %zu fg, %zu bg", model_.seeds(true).size(), model_.seeds(false).size());
    ImGui::SameLine();
    if (ImGui::Button("Cut")) guarded([&] { model_.segmentGraphCut(smoothness_, ""); });
    ImGui::SameLine();
    if (ImGui::Button("Clear seeds")) model_.clearSeeds();
  }
  if (ImGui::CollapsingHeader("Features", ImGuiTreeNodeFlags_DefaultOpen)) {
    const auto& c = model_.document().constraints();
    for (std::size_t i = 0; i < c.features.size(); ++i) {
      const std::string label = fmt::format("{} ({} texels)", c.features[i].name, engine::featureArea(c.features[i]));
      if (ImGui::Selectable(label.c_str(), model_.selected() == static_cast<int>(i)))
        model_.select(static_cast<int>(i));
    }
    if (model_.selected() >= 0 && ImGui::Button("Remove feature"))
      guarded([&] { model_.removeFeature(model_.selected()); });
    for (const engine::FeaturePlacement& p : c.placements) ImGui::BulletText("%s", describePlacement(c, p).c_str());
  }
  if (ImGui::CollapsingHeader("Colour tuning", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!tuning_) {  // follow the document (undo/redo) unless a slider is held
      hue_ = static_cast<float>(model_.document().tuning().hueDegrees);
      saturation_ = static_cast<float>(model_.document().tuning().saturation);
    }
    const bool hueMoved = ImGui::SliderFloat("hue (deg)", &hue_, -180, 180);
    const bool hueDone = ImGui::IsItemDeactivatedAfterEdit();
    const bool hueHeld = ImGui::IsItemActive();
    const bool saturationMoved = ImGui::SliderFloat("saturation", &saturation_, 0, 2);
    const bool saturationDone = ImGui::IsItemDeactivatedAfterEdit();
    tuning_ = hueHeld || ImGui::IsItemActive();
    engine::ColourTuning t = model_.document().tuning();
    t.hueDegrees = hue_;
    t.saturation = saturation_;
    if (hueDone || saturationDone)
      guarded([&] { model_.tune(t); });  // one undo step per slider release
    else if (hueMoved || saturationMoved)
      guarded([&] { model_.previewTuning(t); });
  }
  ImGui::Separator();
  if (ImGui::Button("Undo")) model_.undo();
  ImGui::SameLine();
  if (ImGui::Button("Redo")) model_.redo();
  ImGui::SameLine();
  if (ImGui::Button("Re-synthesize")) guarded([&] { model_.resynthesize(); });
  ImGui::SameLine();
  if (ImGui::Button("Save")) guarded([&] { model_.save(); });
  ImGui::Text("history: %zu undo, %zu redo%s", model_.document().undoDepth(), model_.document().redoDepth(),
              model_.document().modified() ? ", unsaved" : "");
  ImGui::TextWrapped("%s", model_.reportText().c_str());
  ImGui::Separator();
  ImGui::TextWrapped("%s", model_.status().c_str());
  ImGui::End();
}

}  // namespace btf::app
