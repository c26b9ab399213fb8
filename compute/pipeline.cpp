#include "compute/pipeline.h"

#include "compute/vk_check.h"
#include "shaders/spirv_registry.h"

#include <fmt/format.h>

#include <vector>

namespace btf::compute {

ComputePipeline createComputePipeline(const Context& context, std::string_view shaderName) {
  return createComputePipeline(context, shaders::spirv(shaderName), shaderName);
}

ComputePipeline createComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                                      std::string_view name) {
  ComputePipeline result;
  result.name = name;
  result.reflection = reflectSpirv(spirv);
  const ShaderReflection& r = result.reflection;
  const VkPhysicalDeviceLimits& limits = context.limits();
  if (r.stage != VK_SHADER_STAGE_COMPUTE_BIT) fail("shader '{}' is not a compute shader", name);
  for (const ReflectedBinding& b : r.bindings)
    if (b.set != 0) fail("shader '{}': binding '{}' is in set {}; compute pipelines use set 0 only", name, b.name, b.set);
  if (r.pushConstantSize > limits.maxPushConstantsSize)
    fail("shader '{}' needs {} bytes of push constants, device '{}' allows {}", name, r.pushConstantSize,
         context.deviceInfo().name, limits.maxPushConstantsSize);
  if (r.workgroupMemoryBytes > limits.maxComputeSharedMemorySize)
    fail("shader '{}' needs {} bytes of shared memory, device '{}' allows {}", name, r.workgroupMemoryBytes,
         context.deviceInfo().name, limits.maxComputeSharedMemorySize);
  const std::uint64_t invocations = std::uint64_t{r.localSize[0]} * r.localSize[1] * r.localSize[2];
  if (invocations > limits.maxComputeWorkGroupInvocations)
    fail("shader '{}' has {} invocations per workgroup, device '{}' allows {}", name, invocations,
         context.deviceInfo().name, limits.maxComputeWorkGroupInvocations);
  result.pushDescriptorSet = context.cmdPushDescriptorSet();
  result.maxGroupCount = {limits.maxComputeWorkGroupCount[0], limits.maxComputeWorkGroupCount[1],
                          limits.maxComputeWorkGroupCount[2]};

  VkDevice device = context.device();
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const ReflectedBinding& b : r.bindings)
    bindings.push_back({b.binding, b.type, b.count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo setInfo{};
  setInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = static_cast<std::uint32_t>(bindings.size());
  setInfo.pBindings = bindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &result.setLayout));

  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, r.pushConstantSize};
  VkPipelineLayoutCreateInfo layoutInfo{};
  layoutInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &result.setLayout;
  layoutInfo.pushConstantRangeCount = r.pushConstantSize > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &result.layout));

  VkShaderModuleCreateInfo moduleInfo{};

  moduleInfo.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  moduleInfo.codeSize = spirv.size_bytes();
  moduleInfo.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));

  VkComputePipelineCreateInfo pipelineInfo{};

  pipelineInfo.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  pipelineInfo.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = r.entryPoint.c_str();
  pipelineInfo.layout = result.layout;
  const VkResult created = vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipelineInfo, nullptr, &result.pipeline);
  vkDestroyShaderModule(device, module, nullptr);
  if (created != VK_SUCCESS) {
    destroyPipeline(context, result);
    fail("could not create compute pipeline '{}': vkCreateComputePipelines returned {}", name, vkResultName(created));
  }
  return result;
}

void destroyPipeline(const Context& context, ComputePipeline& pipeline) {
  VkDevice device = context.device();
  if (pipeline.pipeline) vkDestroyPipeline(device, pipeline.pipeline, nullptr);
  if (pipeline.layout) vkDestroyPipelineLayout(device, pipeline.layout, nullptr);
  if (pipeline.setLayout) vkDestroyDescriptorSetLayout(device, pipeline.setLayout, nullptr);
  pipeline = ComputePipeline{};
}

std::vector<VkWriteDescriptorSet> bufferDescriptorWrites(std::string_view pipelineName,
                                                         const std::vector<ReflectedBinding>& bindings,
                                                         std::initializer_list<DescriptorInfo> descriptors,
                                                         std::string_view caller) {
  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(descriptors.size());
  std::size_t i = 0;
  for (const DescriptorInfo& d : descriptors) {
    const ReflectedBinding& b = bindings[i++];
    if (b.binding != i - 1 || b.count != 1 ||
        (b.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER && b.type != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER))
      fail("internal error: shader '{}' binding '{}' ({}) is not the single buffer at binding {} that {} binds",
           pipelineName, b.name, b.binding, i - 1, caller);
    VkWriteDescriptorSet write{};
    write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    write.dstBinding = b.binding;
    write.descriptorCount = 1;
    write.descriptorType = b.type;
    write.pBufferInfo = &d.info;
    writes.push_back(write);
  }
  return writes;
}

void dispatch(VkCommandBuffer cmd, const ComputePipeline& pipeline, std::uint32_t threadsX, std::uint32_t threadsY,
              std::span<const std::byte> pushConstants, std::initializer_list<DescriptorInfo> descriptors) {
  const ShaderReflection& r = pipeline.reflection;
  if (pushConstants.size() != r.pushConstantSize)
    fail("internal error: dispatch of '{}' with {} bytes of push constants, the shader declares {}", pipeline.name,
         pushConstants.size(), r.pushConstantSize);
  if (descriptors.size() != r.bindings.size())
    fail("internal error: dispatch of '{}' with {} descriptors, the shader declares {}", pipeline.name,
         descriptors.size(), r.bindings.size());
  BTF_CHECK(threadsX > 0 && threadsY > 0);
  const std::uint32_t groupsX = (threadsX + r.localSize[0] - 1) / r.localSize[0];
  const std::uint32_t groupsY = (threadsY + r.localSize[1] - 1) / r.localSize[1];
  if (groupsX > pipeline.maxGroupCount[0] || groupsY > pipeline.maxGroupCount[1])
    fail("internal error: dispatch of '{}' needs {}×{} workgroups, the device allows {}×{}", pipeline.name, groupsX,
         groupsY, pipeline.maxGroupCount[0], pipeline.maxGroupCount[1]);

  const std::vector<VkWriteDescriptorSet> writes =
      bufferDescriptorWrites(pipeline.name, r.bindings, descriptors, "dispatch()");

  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
  if (!writes.empty())
    pipeline.pushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout, 0,
                               static_cast<std::uint32_t>(writes.size()), writes.data());
  if (!pushConstants.empty())
    vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0,
                       static_cast<std::uint32_t>(pushConstants.size()), pushConstants.data());
  vkCmdDispatch(cmd, groupsX, groupsY, 1);
}

}  // namespace btf::compute
