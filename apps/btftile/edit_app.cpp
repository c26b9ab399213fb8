// The window of `btftile edit`: GLFW + Vulkan swapchain + ImGui panel over one
// CPU-composited frame (issue #7 part 4; paper §3.3, Fig. 7). See edit_app.h.
#include "apps/btftile/edit_app.h"

#include "apps/btftile/viewer_app.h"
#include "apps/btftile/viewer_frame_source.h"
#include "apps/btftile/viewer_overlay.h"
#include "apps/btftile/viewer_swapchain.h"
#include "compute/buffer.h"
#include "compute/commands.h"
#include "compute/vk_check.h"
#include "engine/edit/segmentation.h"
#include "engine/image/image.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <cstring>
#include <utility>

namespace btf::app {

struct EditApp::Vulkan {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  compute::Buffer upload;    // the composite's display bytes
  compute::Buffer readback;  // the presented image, for screenshots
};

namespace {

EditApp* appOf(GLFWwindow* window) { return static_cast<EditApp*>(glfwGetWindowUserPointer(window)); }

std::string glfwErrorText() {
  const char* description = nullptr;
  const int code = glfwGetError(&description);
  return code == GLFW_NO_ERROR ? std::string("no GLFW error")
                               : fmt::format("{} (GLFW error {:#x})", description ? description : "?", code);
}

}  // namespace

EditApp::EditApp(EditModel& model, const EditAppOptions& options)
    : model_(model), options_(options), input_(model), vk_(std::make_unique<Vulkan>()) {
  try {
    Viewer::checkDisplay();
    if (!glfwInit()) fail("edit: GLFW could not start: {}", glfwErrorText());
    glfwStarted_ = true;
    if (!glfwVulkanSupported()) fail("edit: GLFW finds no Vulkan loader or no window-system support in it");
    compute::ContextOptions contextOptions;
    contextOptions.log = options.log;
    contextOptions.graphics = true;
    std::uint32_t extensionCount = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extensionCount);
    if (!extensions) fail("edit: the Vulkan driver cannot present to windows: {}", glfwErrorText());
    for (std::uint32_t i = 0; i < extensionCount; ++i) contextOptions.instanceExtensions.emplace_back(extensions[i]);
    contextOptions.deviceExtensions.emplace_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    auto created = compute::Context::create(contextOptions);
    if (!created) fail("edit: no Vulkan device for the window: {}", created.error());
    context_ = std::move(created).value();

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    const std::string title = fmt::format("btftile edit — {}", model.options().exemplarPath.filename().string());
    window_ = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
    if (!window_) fail("edit: could not open a {}×{} window: {}", options.width, options.height, glfwErrorText());
    glfwSetWindowUserPointer(window_, this);
    // Set before the overlay so ImGui's handlers chain to it. Exceptions must
    // not cross GLFW's C frames: kept and rethrown by frame().
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
      if (action != GLFW_PRESS) return;
      EditApp* app = appOf(w);
      try {
        if (!ImGui::GetCurrentContext() || !ImGui::GetIO().WantTextInput) app->handleKey(key, mods);
      } catch (...) {
        app->callbackError_ = std::current_exception();
      }
    });
    VK_CHECK(glfwCreateWindowSurface(context_->instance(), window_, nullptr, &vk_->surface));
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    swapchain_ = std::make_unique<Swapchain>(*context_, vk_->surface, fbWidth, fbHeight);
    overlay_ = std::make_unique<Overlay>(*context_, window_, *swapchain_);
    rebuild(fbWidth, fbHeight);
    hue_ = static_cast<float>(model.document().tuning().hueDegrees);
    saturation_ = static_cast<float>(model.document().tuning().saturation);
  } catch (...) {
    release();
    throw;
  }
}

EditApp::~EditApp() { release(); }

void EditApp::release() {
  if (context_) vkDeviceWaitIdle(context_->device());
  overlay_.reset();
  if (context_) {
    compute::destroyBuffer(*context_, vk_->upload);
    compute::destroyBuffer(*context_, vk_->readback);
  }
  swapchain_.reset();
  if (vk_->surface) vkDestroySurfaceKHR(context_->instance(), vk_->surface, nullptr);
  vk_->surface = VK_NULL_HANDLE;
  context_.reset();
  if (window_) glfwDestroyWindow(window_);
  window_ = nullptr;
  if (glfwStarted_) glfwTerminate();
  glfwStarted_ = false;
}

void EditApp::rebuild(int fbWidth, int fbHeight) {
  if (static_cast<std::uint32_t>(fbWidth) != swapchain_->extent().width ||
      static_cast<std::uint32_t>(fbHeight) != swapchain_->extent().height) {
    swapchain_->recreate(fbWidth, fbHeight);
    overlay_->setMinImageCount(swapchain_->minImageCount());
  }
  const int width = static_cast<int>(swapchain_->extent().width), height = static_cast<int>(swapchain_->extent().height);
  const engine::TileSynthesisOptions& o = model_.options().synthesis;
  layout_.emplace(width, height, model_.exemplarWidth(), model_.exemplarHeight(), o.set, o.colours, o.tileSize,
                  o.edgeHeight, options_.overlay ? std::min(options_.panelWidth, width / 2) : 0);
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(width) * height * 4;
  if (vk_->upload.size != bytes) {
    vkDeviceWaitIdle(context_->device());
    compute::destroyBuffer(*context_, vk_->upload);
    compute::destroyBuffer(*context_, vk_->readback);
    vk_->upload = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Upload);
    vk_->readback = compute::createBuffer(*context_, bytes, 0, compute::MemoryUse::Readback);
  }
  composedRevision_ = ~0ULL;  // recompose at the new size
}

void EditApp::handleKey(int key, int mods) {
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
  if (key == GLFW_KEY_ESCAPE) close();
  if (ctrl && key == GLFW_KEY_Z) shift ? model_.redo() : model_.undo();
  if (ctrl && key == GLFW_KEY_Y) model_.redo();
}

void EditApp::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void EditApp::pollMouse() {
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  const bool down = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (down && !mouseDown_) {
    // A press on the panel belongs to ImGui; one on the images, and the whole
    // drag that follows (also over the panel), to the editor.
    mouseOurs_ = !(options_.overlay && overlay_->wantsMouse()) && !layout_->panelRect().contains(x, y);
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
  encodeDisplayImage(image, options_.display, swapchain_->bgra(), display_.data());
  composedRevision_ = model_.revision();
  composedDragging_ = dragging;
}

bool EditApp::frame(bool capture) {
  glfwPollEvents();
  if (callbackError_) std::rethrow_exception(std::exchange(callbackError_, nullptr));
  if (glfwWindowShouldClose(window_)) return false;
  int fbWidth = 0, fbHeight = 0;
  glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
  if (fbWidth == 0 || fbHeight == 0) return true;  // minimised
  if (static_cast<std::uint32_t>(fbWidth) != swapchain_->extent().width ||
      static_cast<std::uint32_t>(fbHeight) != swapchain_->extent().height)
    rebuild(fbWidth, fbHeight);
  pollMouse();
  overlay_->beginFrame();
  if (options_.overlay) drawPanel();
  compose();

  swapchain_->waitForFrame();  // the previous frame no longer reads the upload buffer
  std::memcpy(vk_->upload.data, display_.data(), display_.size());
  SwapchainFrame f;
  if (!swapchain_->acquire(f)) {
    overlay_->cancelFrame();
    rebuild(fbWidth, fbHeight);
    return true;
  }
  const VkExtent2D extent = swapchain_->extent();
  transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyBufferToImage(f.cmd, vk_->upload.buffer, f.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  overlay_->record(f.cmd, f.framebuffer, extent);  // leaves PRESENT_SRC_KHR
  if (capture) {
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    vkCmdCopyImageToBuffer(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, vk_->readback.buffer, 1, &region);
    transitionImage(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
    compute::hostReadBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  }
  const bool current = swapchain_->present(f);
  if (capture) {
    swapchain_->waitForFrame();
    const std::size_t pixels = static_cast<std::size_t>(extent.width) * extent.height;
    captured_.resize(pixels * 4);
    const auto* bytes = static_cast<const std::uint8_t*>(vk_->readback.data);
    const bool bgra = swapchain_->bgra();
    for (std::size_t p = 0; p < pixels; ++p) {
      captured_[4 * p + 0] = bytes[4 * p + (bgra ? 2 : 0)];
      captured_[4 * p + 1] = bytes[4 * p + 1];
      captured_[4 * p + 2] = bytes[4 * p + (bgra ? 0 : 2)];
      captured_[4 * p + 3] = 255;
    }
    capturedWidth_ = static_cast<int>(extent.width);
    capturedHeight_ = static_cast<int>(extent.height);
  }
  if (!current) {
    glfwGetFramebufferSize(window_, &fbWidth, &fbHeight);
    if (fbWidth > 0 && fbHeight > 0) rebuild(fbWidth, fbHeight);
  }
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
  if (!options_.quiet) fmt::print("screenshot: {} ({}×{})\n", path.string(), capturedWidth_, capturedHeight_);
}

void EditApp::writeScreenshot(const std::filesystem::path& path) const {
  if (captured_.empty()) fail("edit: {}: no frame was captured to write", path.string());
  engine::Image image(capturedWidth_, capturedHeight_);
  const std::array<float, 256>& decode = engine::srgbDecodeTable();
  for (std::size_t p = 0; p < static_cast<std::size_t>(capturedWidth_) * capturedHeight_; ++p)
    for (std::size_t c = 0; c < 3; ++c) image.rgb[3 * p + c] = decode[captured_[4 * p + c]];
  engine::writeImage(path, image);  // atomic; 8-bit PNG re-encodes the same codes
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
