#pragma once
// Fixture of the GPU tests: a Vulkan context per test on lavapipe with the
// validation layer (unless the environment chose otherwise), skipped with the
// reason when no device exists, and failed on any validation message, those
// of the context's own destruction (leaked objects) included.
#include "compute/context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

namespace btf::compute::testing {

inline constexpr const char* kLavapipeIcd = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";

// Run on lavapipe with validation unless the caller's environment says
// otherwise (VK_DRIVER_FILES / BTFTILE_VALIDATION already set).
inline void useTestEnvironmentDefaults() {
  if (!std::getenv("VK_DRIVER_FILES") && !std::getenv("VK_ICD_FILENAMES") && std::filesystem::exists(kLavapipeIcd))
    setenv("VK_DRIVER_FILES", kLavapipeIcd, 0);
  setenv("BTFTILE_VALIDATION", "1", 0);
}

inline std::string joinMessages(const MessageLog& log) {
  std::string text;
  for (const std::string& m : log.messages()) text += "\n  " + m;
  return text;
}

class GpuTest : public ::testing::Test {
protected:
  void SetUp() override { createContext(false); }

  // forceStaging: take the discrete-GPU transfer path (ContextOptions).
  void createContext(bool forceStaging) {
    expectNoMessages();
    useTestEnvironmentDefaults();
    log_ = std::make_shared<MessageLog>();
    ContextOptions options;
    options.log = log_;
    options.forceStaging = forceStaging;
    Result<std::unique_ptr<Context>> created = Context::create(options);
    if (!created) GTEST_SKIP() << "no Vulkan device: " << created.error();
    context_ = std::move(created).value();
  }

  void TearDown() override { expectNoMessages(); }

  // Destroys the context (its destruction reports leaked objects) and checks
  // that the validation layer said nothing. No context (skipped test): the
  // loader's complaints about a missing driver are expected.
  void expectNoMessages() {
    if (!context_) return;
    context_.reset();
    EXPECT_EQ(log_->count(), 0u) << "validation messages:" << joinMessages(*log_);
  }

  Context& context() { return *context_; }

  std::shared_ptr<MessageLog> log_;
  std::unique_ptr<Context> context_;
};

}  // namespace btf::compute::testing
