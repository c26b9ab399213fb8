// The ImGui overlay of `btftile view` (issue #5 part 8): backend setup on the
// viewer's Vulkan context and the panel (fps, plan, effect toggles, tile sets).
#include "apps/btftile/viewer_overlay.h"

#include "compute/commands.h"
#include "compute/vk_check.h"
#include "engine/util/error.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace btf::app {
namespace {

void checkImGuiVulkan(VkResult result) {
  if (result < 0) fail("ImGui Vulkan backend: a Vulkan call failed with {}", compute::vkResultName(result));
}

VkDescriptorPool createImGuiPool(VkDevice device) {
  // The backend allocates one combined image sampler set (the font texture).
  const std::array<VkDescriptorPoolSize, 1> sizes{{{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4}}};
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  info.maxSets = 4;
  info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  info.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
  return pool;
}

}  // namespace

Overlay::Overlay(compute::Context& context, GLFWwindow* window, const Swapchain& swapchain)
    : context_(context), renderPass_(swapchain.renderPass()) {
  if (ImGui::GetCurrentContext()) fail("viewer: only one ImGui overlay can exist at a time");
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  try {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini in the working folder: runs stay reproducible
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForVulkan(window, true)) fail("viewer: ImGui's GLFW backend failed to initialise");
    glfwInitialised_ = true;
    pool_ = createImGuiPool(context.device());
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = context.instance();
    info.PhysicalDevice = context.physicalDevice();
    info.Device = context.device();
    info.QueueFamily = context.queueFamily();
    info.Queue = context.queue();
    info.PipelineCache = VK_NULL_HANDLE;
    info.DescriptorPool = pool_;
    info.Subpass = 0;
    info.MinImageCount = swapchain.minImageCount();
    info.ImageCount = std::max(swapchain.imageCount(), swapchain.minImageCount());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.Allocator = nullptr;
    info.CheckVkResultFn = checkImGuiVulkan;
    if (!ImGui_ImplVulkan_Init(&info, renderPass_)) fail("viewer: ImGui's Vulkan backend failed to initialise");
    vulkanInitialised_ = true;
    compute::submitAndWait(context, [](VkCommandBuffer cmd) {
      if (!ImGui_ImplVulkan_CreateFontsTexture(cmd)) fail("viewer: ImGui could not create its font texture");
    });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  } catch (...) {
    destroy();
    throw;
  }
}

Overlay::~Overlay() { destroy(); }

void Overlay::destroy() {
  vkDeviceWaitIdle(context_.device());
  if (vulkanInitialised_) ImGui_ImplVulkan_Shutdown();
  if (glfwInitialised_) ImGui_ImplGlfw_Shutdown();
  vulkanInitialised_ = glfwInitialised_ = false;
  if (pool_) vkDestroyDescriptorPool(context_.device(), pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
}

void Overlay::beginFrame() {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Overlay::record(VkCommandBuffer cmd, VkFramebuffer framebuffer, VkExtent2D extent) {
  ImGui::Render();
  VkRenderPassBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  begin.renderPass = renderPass_;
  begin.framebuffer = framebuffer;
  begin.renderArea.extent = extent;
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
}

void Overlay::cancelFrame() { ImGui::EndFrame(); }

void Overlay::setMinImageCount(std::uint32_t count) { ImGui_ImplVulkan_SetMinImageCount(count); }

bool Overlay::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }

PanelChanges drawPanel(PanelModel& model) {
  PanelChanges changes;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("btftile view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%.1f fps (%.1f ms per frame; %s %.1f ms)", model.fps, model.fps > 0 ? 1000.0 / model.fps : 0.0,
              model.frameSource.c_str(), model.frameSeconds * 1000.0);
  ImGui::TextUnformatted("left drag: orbit   right/shift drag: light   1-9: tile set   Esc: quit");

  if (ImGui::CollapsingHeader("Lights and effects", ImGuiTreeNodeFlags_DefaultOpen) && model.toggles) {
    EffectToggles& t = *model.toggles;
    for (std::size_t i = 0; i < model.lightNames.size() && i < t.enabled.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      bool on = t.enabled[i] != 0, shadows = t.shadows[i] != 0;
      if (ImGui::Checkbox(model.lightNames[i].c_str(), &on)) {
        t.enabled[i] = on ? 1 : 0;
        changes.toggles = true;
      }
      ImGui::SameLine();
      if (ImGui::Checkbox("shadows", &shadows)) {
        t.shadows[i] = shadows ? 1 : 0;
        changes.toggles = true;
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Tile sets", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (std::size_t i = 0; i < model.tileSets.size(); ++i) {
      const std::string label = fmt::format("{}: {}", i + 1, model.tileSets[i]);
      if (ImGui::RadioButton(label.c_str(), model.activeTileSet == static_cast<int>(i)))
        changes.tileSet = static_cast<int>(i);
    }
  }
  if (ImGui::CollapsingHeader("Render plan")) ImGui::TextUnformatted(model.plan.c_str());
  if (!model.lastFrame.empty() && ImGui::CollapsingHeader("Last frame"))
    ImGui::TextUnformatted(model.lastFrame.c_str());
  ImGui::End();
  return changes;
}

}  // namespace btf::app
