#pragma once
// A minimal SPIR-V reflection: what btftile needs to build descriptor-set
// layouts, push-constant ranges and dispatch sizes from a shader module, so
// that the C++ side cannot drift from the GLSL (zeux/niagara's approach).
//
// Reads: the entry point and its stage, the workgroup size (LocalSize or
// LocalSizeId), every resource variable's DescriptorSet/Binding and kind
// (storage/uniform buffer, image, sampler), the push-constant block size from
// member Offsets and type sizes, and the total Workgroup (shared) memory.
// Reference: the SPIR-V specification 1.6, sections 2.3 (physical layout) and
// 3 (binary form).
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace btf::compute {

struct ReflectedBinding {
  std::uint32_t set = 0;
  std::uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  std::uint32_t count = 1;  // array size of the descriptor
  std::string name;         // the block's instance or type name, for messages
};

struct ShaderReflection {
  VkShaderStageFlagBits stage = VK_SHADER_STAGE_COMPUTE_BIT;
  std::string entryPoint;
  std::array<std::uint32_t, 3> localSize{1, 1, 1};  // compute shaders: invocations per workgroup
  std::vector<ReflectedBinding> bindings;           // sorted by (set, binding)
  std::uint32_t pushConstantSize = 0;               // bytes up to the end of the last member; 0: none
  std::uint32_t workgroupMemoryBytes = 0;           // shared variables, naturally packed (a lower bound)
};

// Precondition: `words` is a valid module (spirv-val ran at build time) with
// exactly one entry point. Throws btf::Error naming the problem otherwise.
ShaderReflection reflectSpirv(std::span<const std::uint32_t> words);

}  // namespace btf::compute
