#include "compute/context.h"
#include "compute/device_select.h"
#include "compute/vk_check.h"
#include "gpu_test.h"

#include <gtest/gtest.h>

#include <vector>

namespace btf::compute {
namespace {

DeviceInfo device(std::uint32_t index, const char* name, DeviceKind kind, bool usable = true) {
  DeviceInfo d;
  d.index = index;
  d.name = name;
  d.kind = kind;
  d.usable = usable;
  if (!usable) d.unusableReason = "lacks VK_KHR_push_descriptor";
  return d;
}

// Selection is a pure rule over device descriptions, so it is tested without
// a driver: discrete > integrated > virtual > CPU, first of equals, filter by
// name, and CPU devices accepted when they are all there is.
TEST(PickDevice, PrefersDiscreteButAcceptsCpu) {
  const std::vector<DeviceInfo> mixed = {device(0, "llvmpipe (LLVM 15)", DeviceKind::Cpu),
                                         device(1, "Intel UHD 630", DeviceKind::Integrated),
                                         device(2, "NVIDIA RTX 4090", DeviceKind::Discrete),
                                         device(3, "NVIDIA RTX 3090", DeviceKind::Discrete)};
  EXPECT_EQ(pickDevice(mixed, "").value(), 2u);
  EXPECT_EQ(pickDevice(mixed, "LLVMPIPE").value(), 0u);
  EXPECT_EQ(pickDevice(mixed, "3090").value(), 3u);
  const std::vector<DeviceInfo> cpuOnly = {device(0, "llvmpipe", DeviceKind::Cpu)};
  EXPECT_EQ(pickDevice(cpuOnly, "").value(), 0u);
}

TEST(PickDevice, ExplainsFailures) {
  const std::vector<DeviceInfo> devices = {device(0, "llvmpipe", DeviceKind::Cpu),
                                           device(1, "Old GPU", DeviceKind::Discrete, false)};
  EXPECT_EQ(pickDevice(devices, "").value(), 0u);  // the unusable discrete one is skipped

  const Result<std::size_t> noMatch = pickDevice(devices, "radeon");
  ASSERT_FALSE(noMatch);
  EXPECT_NE(noMatch.error().find("'radeon' matches no Vulkan device"), std::string::npos) << noMatch.error();
  EXPECT_NE(noMatch.error().find("llvmpipe"), std::string::npos) << noMatch.error();

  const Result<std::size_t> unusable = pickDevice(devices, "old");
  ASSERT_FALSE(unusable);
  EXPECT_NE(unusable.error().find("lacks VK_KHR_push_descriptor"), std::string::npos) << unusable.error();

  const Result<std::size_t> none = pickDevice({}, "");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().find("no Vulkan driver found"), std::string::npos) << none.error();
  EXPECT_THROW((void)none.value(), btf::Error);
}

TEST(VkCheck, NamesTheCallAndResult) {
  EXPECT_EQ(vkResultName(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
  EXPECT_EQ(vkResultName(static_cast<VkResult>(-12345)), "VkResult(-12345)");
  try {
    VK_CHECK(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    FAIL() << "VK_CHECK did not throw";
  } catch (const btf::Error& e) {
    EXPECT_NE(std::string(e.what()).find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << e.what();
  }
  VK_CHECK(VK_INCOMPLETE);  // positive codes are not failures
}

using ContextTest = testing::GpuTest;

TEST_F(ContextTest, CreatesAComputeContext) {
  const DeviceInfo& info = context().deviceInfo();
  EXPECT_FALSE(info.name.empty());
  EXPECT_TRUE(info.usable);
  EXPECT_GE(context().apiVersion(), VK_API_VERSION_1_2);
  EXPECT_NE(context().device(), VK_NULL_HANDLE);
  EXPECT_NE(context().queue(), VK_NULL_HANDLE);
  EXPECT_NE(context().cmdPushDescriptorSet(), nullptr);
  if (validationRequestedByEnvironment()) {
    EXPECT_TRUE(context().validationEnabled());
  }
  std::printf("device: %s (%s, Vulkan %s, %s)\n", info.name.c_str(), deviceKindName(info.kind),
              formatVulkanVersion(info.apiVersion).c_str(), info.driverInfo.c_str());
}

TEST_F(ContextTest, ListDevicesAgreesWithTheContext) {
  const Result<DeviceList> list = listDevices();
  ASSERT_TRUE(list) << list.error();
  ASSERT_GE(list.value().chosen, 0) << list.value().chooseError;
  EXPECT_EQ(list.value().devices[static_cast<std::size_t>(list.value().chosen)].name, context().deviceInfo().name);
}

TEST_F(ContextTest, UnknownDeviceFilterIsAnError) {
  ContextOptions options;
  options.device = "no such device 1234";
  const Result<std::unique_ptr<Context>> other = Context::create(options);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().find("no such device 1234"), std::string::npos) << other.error();
}

}  // namespace
}  // namespace btf::compute
