#pragma once
// Recording helpers: one-shot submission and the few memory barriers the
// compute passes need (niagara style: small functions, no render graph).
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <functional>

namespace btf::compute {

// Records `record` into a fresh primary command buffer, submits it to the
// context's queue and waits for its fence. Throws btf::Error on Vulkan failure.
void submitAndWait(Context& context, const std::function<void(VkCommandBuffer)>& record);

// Makes `srcAccess` writes of `srcStage` available and visible to `dstAccess`
// in `dstStage` (a global memory barrier: buffers only, no layout changes).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                   VkPipelineStageFlags dstStage, VkAccessFlags dstAccess);

// Compute-shader writes -> the next compute shader's reads (and writes).
void computeBarrier(VkCommandBuffer cmd);

// Device writes -> host reads of mapped memory after the fence is waited on.
void hostReadBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess);

}  // namespace btf::compute
