#pragma once
// The Dear ImGui overlay of `btftile view` (issue #5 part 8): the GLFW and
// Vulkan backends of ImGui set up on the viewer's context and swapchain render
// pass, and the one panel the viewer shows — frame rate, the active render
// plan (RenderPlan::explain), effect toggles per light, and the tile-set list.
//
// ImGui keeps its state in one process-wide context (its design, not ours), so
// at most one Overlay exists at a time; the constructor checks that.
#include "apps/btftile/viewer_controls.h"
#include "apps/btftile/viewer_swapchain.h"
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

struct GLFWwindow;

namespace btf::app {

// What the panel shows and edits this frame.
struct PanelModel {
  double fps = 0;             // frames per second, averaged by the caller
  double frameSeconds = 0;    // the frame source's time for the last frame
  std::string frameSource;    // e.g. "CPU reference renderer"
  std::string plan;           // RenderPlan::explain()
  std::string lastFrame;      // RenderStats::summary of the last frame (may be empty)
  std::vector<std::string> lightNames;  // per scene light, e.g. "0 point"
  EffectToggles* toggles = nullptr;     // edited in place
  std::vector<std::string> tileSets;    // file names of set 0, 1, ...
  int activeTileSet = 0;
};

struct PanelChanges {
  bool toggles = false;  // a checkbox changed: plan again
  int tileSet = -1;      // a tile set was picked (0-based), -1: none
};

class Overlay {
public:
  // Installs ImGui's GLFW callbacks (chaining to those the window already has,
  // so the viewer's key and mouse handlers keep working) and uploads the font
  // texture. Throws btf::Error if an Overlay already exists or setup fails.
  Overlay(compute::Context& context, GLFWwindow* window, const Swapchain& swapchain);
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  // Starts an ImGui frame; build widgets (drawPanel) between this and record().
  void beginFrame();
  // Finishes the ImGui frame and records the overlay render pass into `cmd`
  // (the image must be in TRANSFER_DST_OPTIMAL layout; it leaves in
  // PRESENT_SRC_KHR, see viewer_swapchain.h).
  void record(VkCommandBuffer cmd, VkFramebuffer framebuffer, VkExtent2D extent);
  // Ends a frame begun with beginFrame() that will not be drawn (the
  // swapchain was out of date).
  void cancelFrame();
  // After a swapchain rebuild with a different minimum image count.
  void setMinImageCount(std::uint32_t count);
  // True while the pointer is over the panel: camera drags are ImGui's then.
  bool wantsMouse() const;

private:
  compute::Context& context_;
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  bool glfwInitialised_ = false;
  bool vulkanInitialised_ = false;
  void destroy();
};

// Builds the panel window; returns what the user changed.
PanelChanges drawPanel(PanelModel& model);

}  // namespace btf::app
