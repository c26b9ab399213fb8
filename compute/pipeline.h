#pragma once
// Compute pipelines whose descriptor-set layout and push-constant range come
// from the shader's own SPIR-V (compute/spirv_reflect.h), and dispatch(),
// which checks the push constants against that reflection and turns thread
// counts into workgroup counts.
//
// Resources are bound with push descriptors (VK_KHR_push_descriptor, which
// device selection requires): each dispatch names its buffers, so there are
// no descriptor pools or sets to manage.
#include "compute/buffer.h"
#include "compute/context.h"
#include "compute/spirv_reflect.h"

#include <vulkan/vulkan.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace btf::compute {

struct ComputePipeline {
  std::string name;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  ShaderReflection reflection;
  // Copied from the context so dispatch() needs only the command buffer.
  PFN_vkCmdPushDescriptorSetKHR pushDescriptorSet = nullptr;
  std::array<std::uint32_t, 3> maxGroupCount{};
};

// Builds the pipeline of embedded shader `shaderName` (btf::shaders::spirv).
// Throws btf::Error when the shader uses descriptor sets other than 0, needs
// more shared memory or push-constant space than the device has, or Vulkan
// fails.
ComputePipeline createComputePipeline(const Context& context, std::string_view shaderName);
ComputePipeline createComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                                      std::string_view name);
void destroyPipeline(const Context& context, ComputePipeline& pipeline);

// One buffer binding, in the order of the shader's bindings (0, 1, ...).
struct DescriptorInfo {
  DescriptorInfo(const Buffer& buffer) : info{buffer.buffer, 0, VK_WHOLE_SIZE} {}  // NOLINT: implicit on purpose
  DescriptorInfo(VkBuffer buffer, VkDeviceSize offset, VkDeviceSize range) : info{buffer, offset, range} {}
  VkDescriptorBufferInfo info;
};

// The push-descriptor writes binding `descriptors` to `bindings` (as
// reflected; each must be the single buffer at binding 0, 1, ... in order).
// `caller` names the binding function in the internal error otherwise.
// The writes point into `descriptors`: use them before it goes away.
std::vector<VkWriteDescriptorSet> bufferDescriptorWrites(std::string_view pipelineName,
                                                         const std::vector<ReflectedBinding>& bindings,
                                                         std::initializer_list<DescriptorInfo> descriptors,
                                                         std::string_view caller);

// Records bind + push descriptors + push constants + vkCmdDispatch with
// ceil(threadsX / localSize.x) × ceil(threadsY / localSize.y) workgroups.
// Preconditions (checked): pushConstants.size() equals the shader's push-
// constant block size; one descriptor per binding, bindings numbered 0..n-1
// and all buffers; the group counts fit the device limits; threadsX, threadsY
// > 0.
void dispatch(VkCommandBuffer cmd, const ComputePipeline& pipeline, std::uint32_t threadsX, std::uint32_t threadsY,
              std::span<const std::byte> pushConstants, std::initializer_list<DescriptorInfo> descriptors);

template <typename PushConstants>
void dispatch(VkCommandBuffer cmd, const ComputePipeline& pipeline, std::uint32_t threadsX, std::uint32_t threadsY,
              const PushConstants& pushConstants, std::initializer_list<DescriptorInfo> descriptors) {
  static_assert(std::is_trivially_copyable_v<PushConstants>, "push constants are copied byte for byte");
  dispatch(cmd, pipeline, threadsX, threadsY, std::as_bytes(std::span(&pushConstants, 1)), descriptors);
}

}  // namespace btf::compute
