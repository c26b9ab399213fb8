#include "compute/buffer.h"
#include "gpu_test.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace btf::compute {
namespace {

// findMemoryType on a made-up device: type 0 device-local only, type 1
// host-visible+coherent, type 2 host-visible+coherent+cached.
TEST(FindMemoryType, RequiredPreferredAvoided) {
  VkPhysicalDeviceMemoryProperties memory{};
  memory.memoryTypeCount = 3;
  memory.memoryTypes[0].propertyFlags = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  memory.memoryTypes[1].propertyFlags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  memory.memoryTypes[2].propertyFlags =
      memory.memoryTypes[1].propertyFlags | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  const VkMemoryPropertyFlags mappable = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  EXPECT_EQ(findMemoryType(memory, 0b111, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, 0), 0);
  EXPECT_EQ(findMemoryType(memory, 0b111, mappable, VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0), 2);
  EXPECT_EQ(findMemoryType(memory, 0b011, mappable, VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0), 1);  // type bits
  EXPECT_EQ(findMemoryType(memory, 0b111, mappable, 0, VK_MEMORY_PROPERTY_HOST_CACHED_BIT), 1);
  EXPECT_EQ(findMemoryType(memory, 0b001, mappable, 0, 0), -1);
}

using BufferTest = testing::GpuTest;

TEST_F(BufferTest, RoundTripEveryUse) {
  std::vector<float> data(10007);
  std::iota(data.begin(), data.end(), -5.0f);
  for (MemoryUse use : {MemoryUse::Device, MemoryUse::Upload, MemoryUse::Readback}) {
    Buffer buffer = createBuffer(context(), data.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, use);
    if (use != MemoryUse::Device) {
      EXPECT_NE(buffer.data, nullptr);
    }
    uploadBuffer(context(), buffer, data.data(), data.size() * sizeof(float));
    std::vector<float> back(data.size(), 0.0f);
    readbackBuffer(context(), buffer, back.data(), back.size() * sizeof(float));
    EXPECT_EQ(back, data);
    destroyBuffer(context(), buffer);
    EXPECT_EQ(buffer.buffer, VK_NULL_HANDLE);
  }
}

// The staging path (what a discrete GPU takes) on any device: with
// forceStaging, device buffers are not mapped and go through transfers.
TEST_F(BufferTest, StagingPathWithOffsets) {
  createContext(/*forceStaging=*/true);
  ASSERT_NE(context_, nullptr);
  std::vector<std::uint32_t> data(4096);
  std::iota(data.begin(), data.end(), 7u);
  Buffer buffer = createBuffer(context(), 2 * data.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  EXPECT_EQ(buffer.data, nullptr);
  uploadBuffer(context(), buffer, data.data(), data.size() * 4, data.size() * 4);
  std::vector<std::uint32_t> back(data.size());
  readbackBuffer(context(), buffer, back.data(), back.size() * 4, data.size() * 4);
  EXPECT_EQ(back, data);
  destroyBuffer(context(), buffer);
}

}  // namespace
}  // namespace btf::compute
