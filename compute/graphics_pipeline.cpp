// Graphics pipelines from reflected SPIR-V (graphics_pipeline.h).
#include "compute/graphics_pipeline.h"

#include "compute/vk_check.h"
#include "shaders/spirv_registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace btf::compute {
namespace {

VkShaderModule createModule(VkDevice device, std::span<const std::uint32_t> spirv) {
  VkShaderModuleCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &module));
  return module;
}

// Adds `stage`'s bindings to the merged list (sorted by binding).
void mergeBindings(GraphicsPipeline& p, const ShaderReflection& r, const std::string& shader) {
  for (const ReflectedBinding& b : r.bindings) {
    if (b.set != 0)
      fail("shader '{}': binding '{}' is in set {}; graphics pipelines use set 0 only", shader, b.name, b.set);
    auto it = std::find_if(p.bindings.begin(), p.bindings.end(),
                           [&](const ReflectedBinding& o) { return o.binding == b.binding; });
    if (it == p.bindings.end()) {
      p.bindings.push_back(b);
      p.bindingStages.push_back(r.stage);
      continue;
    }
    if (it->type != b.type || it->count != b.count)
      fail("pipeline '{}': binding {} ('{}') has different types in the two stages", p.name, b.binding, b.name);
    p.bindingStages[static_cast<std::size_t>(it - p.bindings.begin())] |= r.stage;
  }
}

VkRenderPass createRenderPass(VkDevice device, const GraphicsPipelineDesc& desc) {
  std::vector<VkAttachmentDescription> attachments;
  std::vector<VkAttachmentReference> colorRefs;
  for (VkFormat format : desc.colorFormats) {
    VkAttachmentDescription a{};
    a.format = format;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    a.finalLayout = desc.colorFinalLayout;
    colorRefs.push_back({static_cast<std::uint32_t>(attachments.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    attachments.push_back(a);
  }
  const bool depth = desc.depthFormat != VK_FORMAT_UNDEFINED;
  const VkAttachmentReference depthRef{static_cast<std::uint32_t>(attachments.size()),
                                       VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  if (depth) {
    VkAttachmentDescription a{};
    a.format = desc.depthFormat;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    a.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    a.finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    attachments.push_back(a);
  }
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = static_cast<std::uint32_t>(colorRefs.size());
  subpass.pColorAttachments = colorRefs.data();
  subpass.pDepthStencilAttachment = depth ? &depthRef : nullptr;
  constexpr VkPipelineStageFlags kAttachmentStages = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                     VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                     VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  std::array<VkSubpassDependency, 2> dependencies{};
  // Earlier transfers (last frame's copy of the same image) before the clear.
  dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[0].dstSubpass = 0;
  dependencies[0].srcStageMask = kAttachmentStages | VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[0].srcAccessMask = 0;
  dependencies[0].dstStageMask = kAttachmentStages;
  dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  // The colour writes before transfers that read the result.
  dependencies[1].srcSubpass = 0;
  dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
  info.attachmentCount = static_cast<std::uint32_t>(attachments.size());
  info.pAttachments = attachments.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = static_cast<std::uint32_t>(dependencies.size());
  info.pDependencies = dependencies.data();
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &pass));
  return pass;
}

}  // namespace

GraphicsPipeline createGraphicsPipeline(const Context& context, const GraphicsPipelineDesc& desc) {
  GraphicsPipeline result;
  result.name = desc.vertexShader + "+" + desc.fragmentShader;
  const std::span<const std::uint32_t> vertexWords = shaders::spirv(desc.vertexShader);
  const std::span<const std::uint32_t> fragmentWords = shaders::spirv(desc.fragmentShader);
  const ShaderReflection vertex = reflectSpirv(vertexWords);
  const ShaderReflection fragment = reflectSpirv(fragmentWords);
  if (vertex.stage != VK_SHADER_STAGE_VERTEX_BIT) fail("shader '{}' is not a vertex shader", desc.vertexShader);
  if (fragment.stage != VK_SHADER_STAGE_FRAGMENT_BIT)
    fail("shader '{}' is not a fragment shader", desc.fragmentShader);
  mergeBindings(result, vertex, desc.vertexShader);
  mergeBindings(result, fragment, desc.fragmentShader);
  // dispatch-style binding by position needs bindings 0..n−1.
  std::vector<std::size_t> order(result.bindings.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return result.bindings[a].binding < result.bindings[b].binding; });
  std::vector<ReflectedBinding> sorted;
  std::vector<VkShaderStageFlags> stages;
  for (std::size_t i : order) {
    sorted.push_back(result.bindings[i]);
    stages.push_back(result.bindingStages[i]);
  }
  result.bindings = std::move(sorted);
  result.bindingStages = std::move(stages);

  result.pushConstantSize = std::max(vertex.pushConstantSize, fragment.pushConstantSize);
  if (vertex.pushConstantSize > 0) result.pushConstantStages |= VK_SHADER_STAGE_VERTEX_BIT;
  if (fragment.pushConstantSize > 0) result.pushConstantStages |= VK_SHADER_STAGE_FRAGMENT_BIT;
  if (result.pushConstantSize > context.limits().maxPushConstantsSize)
    fail("pipeline '{}' needs {} bytes of push constants, device '{}' allows {}", result.name,
         result.pushConstantSize, context.deviceInfo().name, context.limits().maxPushConstantsSize);
  result.pushDescriptorSet = context.cmdPushDescriptorSet();

  VkDevice device = context.device();
  std::vector<VkDescriptorSetLayoutBinding> layoutBindings;
  for (std::size_t i = 0; i < result.bindings.size(); ++i) {
    const ReflectedBinding& b = result.bindings[i];
    layoutBindings.push_back({b.binding, b.type, b.count, result.bindingStages[i], nullptr});
  }
  VkDescriptorSetLayoutCreateInfo setInfo{};
  setInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = static_cast<std::uint32_t>(layoutBindings.size());
  setInfo.pBindings = layoutBindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &result.setLayout));

  const VkPushConstantRange range{result.pushConstantStages, 0, result.pushConstantSize};
  VkPipelineLayoutCreateInfo layoutInfo{};
  layoutInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &result.setLayout;
  layoutInfo.pushConstantRangeCount = result.pushConstantSize > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &result.layout));

  result.renderPass = createRenderPass(device, desc);
  result.colorAttachments = static_cast<std::uint32_t>(desc.colorFormats.size());
  result.hasDepth = desc.depthFormat != VK_FORMAT_UNDEFINED;
  const VkShaderModule vertexModule = createModule(device, vertexWords);
  const VkShaderModule fragmentModule = createModule(device, fragmentWords);
  std::array<VkPipelineShaderStageCreateInfo, 2> stageInfo{};
  stageInfo[0].sType = stageInfo[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stageInfo[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stageInfo[0].module = vertexModule;
  stageInfo[0].pName = vertex.entryPoint.c_str();
  stageInfo[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stageInfo[1].module = fragmentModule;
  stageInfo[1].pName = fragment.entryPoint.c_str();

  VkPipelineVertexInputStateCreateInfo vertexInput{};
  vertexInput.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
  VkPipelineInputAssemblyStateCreateInfo assembly{};
  assembly.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{};
  viewport.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{};
  raster.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cullMode;
  raster.frontFace = desc.frontFace;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{};
  multisample.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  const bool depth = desc.depthFormat != VK_FORMAT_UNDEFINED;
  VkPipelineDepthStencilStateCreateInfo depthStencil{};
  depthStencil.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
  depthStencil.depthTestEnable = depth && desc.depthTest ? VK_TRUE : VK_FALSE;
  depthStencil.depthWriteEnable = depthStencil.depthTestEnable;
  depthStencil.depthCompareOp = VK_COMPARE_OP_LESS;
  std::vector<VkPipelineColorBlendAttachmentState> blends(desc.colorFormats.size());
  for (VkPipelineColorBlendAttachmentState& b : blends) {
    b.colorWriteMask =
        VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    if (desc.alphaBlend) {
      b.blendEnable = VK_TRUE;
      b.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
      b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      b.colorBlendOp = VK_BLEND_OP_ADD;
      b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      b.alphaBlendOp = VK_BLEND_OP_ADD;
    }
  }
  VkPipelineColorBlendStateCreateInfo blend{};
  blend.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
  blend.attachmentCount = static_cast<std::uint32_t>(blends.size());
  blend.pAttachments = blends.data();
  const std::array<VkDynamicState, 2> dynamicStates{VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{};
  dynamic.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
  dynamic.dynamicStateCount = static_cast<std::uint32_t>(dynamicStates.size());
  dynamic.pDynamicStates = dynamicStates.data();
  VkGraphicsPipelineCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
  info.stageCount = static_cast<std::uint32_t>(stageInfo.size());
  info.pStages = stageInfo.data();
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depthStencil;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = result.layout;
  info.renderPass = result.renderPass;
  info.subpass = 0;
  const VkResult created = vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &result.pipeline);
  vkDestroyShaderModule(device, vertexModule, nullptr);
  vkDestroyShaderModule(device, fragmentModule, nullptr);
  if (created != VK_SUCCESS) {
    const std::string name = result.name;
    destroyPipeline(context, result);
    fail("could not create graphics pipeline '{}': vkCreateGraphicsPipelines returned {}", name,
         vkResultName(created));
  }
  return result;
}

void destroyPipeline(const Context& context, GraphicsPipeline& pipeline) {
  VkDevice device = context.device();
  if (pipeline.pipeline) vkDestroyPipeline(device, pipeline.pipeline, nullptr);
  if (pipeline.layout) vkDestroyPipelineLayout(device, pipeline.layout, nullptr);
  if (pipeline.setLayout) vkDestroyDescriptorSetLayout(device, pipeline.setLayout, nullptr);
  if (pipeline.renderPass) vkDestroyRenderPass(device, pipeline.renderPass, nullptr);
  pipeline = GraphicsPipeline{};
}

VkFramebuffer createFramebuffer(const Context& context, const GraphicsPipeline& pipeline,
                                std::span<const VkImageView> views, std::uint32_t width, std::uint32_t height) {
  if (views.size() != pipeline.colorAttachments + (pipeline.hasDepth ? 1u : 0u))
    fail("internal error: framebuffer for '{}' with {} views, the render pass has {} attachments", pipeline.name,
         views.size(), pipeline.colorAttachments + (pipeline.hasDepth ? 1u : 0u));
  VkFramebufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
  info.renderPass = pipeline.renderPass;
  info.attachmentCount = static_cast<std::uint32_t>(views.size());
  info.pAttachments = views.data();
  info.width = width;
  info.height = height;
  info.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFramebuffer(context.device(), &info, nullptr, &framebuffer));
  return framebuffer;
}

void beginRenderPass(VkCommandBuffer cmd, const GraphicsPipeline& pipeline, VkFramebuffer framebuffer,
                     std::uint32_t width, std::uint32_t height, const VkClearColorValue& clearColor) {
  std::vector<VkClearValue> clears(pipeline.colorAttachments + (pipeline.hasDepth ? 1u : 0u));
  for (std::uint32_t i = 0; i < pipeline.colorAttachments; ++i) clears[i].color = clearColor;
  if (pipeline.hasDepth) clears.back().depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
  info.renderPass = pipeline.renderPass;
  info.framebuffer = framebuffer;
  info.renderArea = {{0, 0}, {width, height}};
  info.clearValueCount = static_cast<std::uint32_t>(clears.size());
  info.pClearValues = clears.data();
  vkCmdBeginRenderPass(cmd, &info, VK_SUBPASS_CONTENTS_INLINE);
  setViewport(cmd, width, height);
}

void bindGraphics(VkCommandBuffer cmd, const GraphicsPipeline& pipeline, std::span<const std::byte> pushConstants,
                  std::initializer_list<DescriptorInfo> descriptors) {
  if (pushConstants.size() != pipeline.pushConstantSize)
    fail("internal error: draw with '{}' with {} bytes of push constants, the shaders declare {}", pipeline.name,
         pushConstants.size(), pipeline.pushConstantSize);
  if (descriptors.size() != pipeline.bindings.size())
    fail("internal error: draw with '{}' with {} descriptors, the shaders declare {}", pipeline.name,
         descriptors.size(), pipeline.bindings.size());
  const std::vector<VkWriteDescriptorSet> writes =
      bufferDescriptorWrites(pipeline.name, pipeline.bindings, descriptors, "bindGraphics()");
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.pipeline);
  if (!writes.empty())
    pipeline.pushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout, 0,
                               static_cast<std::uint32_t>(writes.size()), writes.data());
  if (!pushConstants.empty())
    vkCmdPushConstants(cmd, pipeline.layout, pipeline.pushConstantStages, 0,
                       static_cast<std::uint32_t>(pushConstants.size()), pushConstants.data());
}

void setViewport(VkCommandBuffer cmd, std::uint32_t width, std::uint32_t height) {
  const VkViewport viewport{0, 0, static_cast<float>(width), static_cast<float>(height), 0, 1};
  const VkRect2D scissor{{0, 0}, {width, height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

}  // namespace btf::compute
