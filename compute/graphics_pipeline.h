#pragma once
// Graphics pipelines for the raster renderer (compute/gpu_renderer.h) and the
// viewer, built like compute pipelines (compute/pipeline.h): descriptor-set
// layout and push-constant range come from the vertex and fragment shaders'
// own SPIR-V (compute/spirv_reflect.h), resources are bound with push
// descriptors, and draws check the push constants against the reflection.
//
// Each pipeline owns a one-subpass render pass made from its attachment
// formats (colour: cleared, stored, left in colorFinalLayout; depth: cleared,
// discarded), so a caller needs only a framebuffer (createFramebuffer) —
// classic render passes rather than dynamic rendering, which the context does
// not enable. Vertex data is pulled from storage buffers by the vertex shader
// (gl_VertexIndex), so there is no vertex input state; viewport and scissor
// are dynamic state (setViewport()).
#include "compute/buffer.h"
#include "compute/context.h"
#include "compute/pipeline.h"
#include "compute/spirv_reflect.h"

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace btf::compute {

struct GraphicsPipelineDesc {
  // Embedded shader names (btf::shaders::spirv), e.g. "render_gbuffer.vert".
  std::string vertexShader;
  std::string fragmentShader;
  std::vector<VkFormat> colorFormats;          // one per colour attachment (fragment outputs 0..n−1)
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment
  bool depthTest = true;                       // LESS, with writes (only with a depth format)
  VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  bool alphaBlend = false;  // colour attachments blend src·α + dst·(1 − α) (overlays)
  // Layout of the colour attachments after the pass; the dependency at the end
  // of the pass makes the writes visible to transfers (copies, blits).
  VkImageLayout colorFinalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
};

struct GraphicsPipeline {
  std::string name;  // "<vertex>+<fragment>"
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkRenderPass renderPass = VK_NULL_HANDLE;
  std::uint32_t colorAttachments = 0;
  bool hasDepth = false;
  // Bindings of both stages, merged by binding number, with their stages.
  std::vector<ReflectedBinding> bindings;
  std::vector<VkShaderStageFlags> bindingStages;
  std::uint32_t pushConstantSize = 0;  // the larger of the two stages' blocks
  VkShaderStageFlags pushConstantStages = 0;
  PFN_vkCmdPushDescriptorSetKHR pushDescriptorSet = nullptr;
};

// Throws btf::Error when a shader is missing or of the wrong stage, uses a
// descriptor set other than 0, the two stages disagree on a binding's type,
// the push constants exceed the device limit, or Vulkan fails.
GraphicsPipeline createGraphicsPipeline(const Context& context, const GraphicsPipelineDesc& desc);
void destroyPipeline(const Context& context, GraphicsPipeline& pipeline);

// A framebuffer of the pipeline's render pass: the colour views in order, then
// the depth view (when the pipeline has depth). Throws btf::Error if the
// number of views does not match the pipeline's attachments.
VkFramebuffer createFramebuffer(const Context& context, const GraphicsPipeline& pipeline,
                                std::span<const VkImageView> views, std::uint32_t width, std::uint32_t height);

// Begins the pipeline's render pass on `framebuffer` over (0, 0, width,
// height), clearing colour attachments to `clearColor` (as uint32 for integer
// formats, float otherwise: the caller chooses the union member's meaning)
// and depth to 1; sets the viewport. End with vkCmdEndRenderPass.
void beginRenderPass(VkCommandBuffer cmd, const GraphicsPipeline& pipeline, VkFramebuffer framebuffer,
                     std::uint32_t width, std::uint32_t height, const VkClearColorValue& clearColor);

// Binds the pipeline, pushes one buffer descriptor per binding (in binding
// order 0..n−1) and the push constants. Preconditions (checked): sizes match
// the reflection; every binding is a single buffer.
void bindGraphics(VkCommandBuffer cmd, const GraphicsPipeline& pipeline, std::span<const std::byte> pushConstants,
                  std::initializer_list<DescriptorInfo> descriptors);

template <typename PushConstants>
void bindGraphics(VkCommandBuffer cmd, const GraphicsPipeline& pipeline, const PushConstants& pushConstants,
                  std::initializer_list<DescriptorInfo> descriptors) {
  static_assert(std::is_trivially_copyable_v<PushConstants>, "push constants are copied byte for byte");
  bindGraphics(cmd, pipeline, std::as_bytes(std::span(&pushConstants, 1)), descriptors);
}

// Viewport (0, 0, width, height, depth 0..1) and the same scissor.
void setViewport(VkCommandBuffer cmd, std::uint32_t width, std::uint32_t height);

}  // namespace btf::compute
