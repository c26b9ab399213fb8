#pragma once
// Buffers: a VkBuffer with its own VkDeviceMemory (one allocation per buffer;
// btftile creates few, large, long-lived buffers, so no sub-allocator), plus
// upload/readback helpers that pick a mapped copy or a staging transfer.
#include "compute/context.h"

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>

namespace btf::compute {

enum class MemoryUse {
  // Read and written by shaders. Device-local; also host-visible and mapped
  // on unified-memory devices (integrated GPUs, lavapipe), never mapped
  // elsewhere.
  Device,
  // Written by the host, read by the device once (staging, constants).
  // Host-visible and coherent, always mapped.
  Upload,
  // Written by the device, read by the host. Host-visible, coherent, cached
  // where the device offers it; always mapped.
  Readback,
};

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* data = nullptr;   // persistent mapping, or nullptr when not host-visible
  VkDeviceSize size = 0;  // bytes
};

// Precondition: size > 0. Adds TRANSFER_SRC/DST to `usage` so every buffer can
// take part in staging copies. Throws btf::Error when no memory type fits or
// the allocation fails (the message names the size and use).
Buffer createBuffer(const Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);
void destroyBuffer(const Context& context, Buffer& buffer);  // no-op for an empty Buffer

// Copies `bytes` from host memory into buffer[offset, offset + bytes): a memcpy
// when the buffer is mapped, otherwise a staging buffer and a transfer that is
// complete when this returns. Preconditions: offset + bytes <= buffer.size, and
// no submitted work still uses that range.
void uploadBuffer(Context& context, const Buffer& buffer, const void* data, std::size_t bytes,
                  VkDeviceSize offset = 0);
// The reverse. Preconditions: as above, and the work that wrote the range has
// completed with a hostReadBarrier() (compute/commands.h) before its fence.
void readbackBuffer(Context& context, const Buffer& buffer, void* data, std::size_t bytes, VkDeviceSize offset = 0);

// Index of a memory type allowed by `typeBits` that has all `required` flags,
// preferring the one with most `preferred` flags and none of `avoided`; -1 if
// none has the required flags.
int findMemoryType(const VkPhysicalDeviceMemoryProperties& memory, std::uint32_t typeBits,
                   VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred, VkMemoryPropertyFlags avoided);

}  // namespace btf::compute
