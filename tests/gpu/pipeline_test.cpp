#include "compute/commands.h"
#include "compute/pipeline.h"
#include "compute/spirv_reflect.h"
#include "gpu_test.h"
#include "shaders/shared_layout.h"
#include "shaders/spirv_registry.h"

#include <gtest/gtest.h>

namespace btf::compute {
namespace {

TEST(SpirvRegistry, LooksUpByName) {
  EXPECT_FALSE(shaders::spirv("sh_fit_project").empty());
  EXPECT_EQ(shaders::spirv("sh_fit_project").data(), shaders::spirv("sh_fit_project.comp").data());
  EXPECT_EQ(shaders::spirv("sh_fit_project")[0], 0x07230203u);  // SPIR-V magic, host order
  EXPECT_THROW(shaders::spirv("no_such_shader"), btf::Error);
  EXPECT_GE(shaders::shaderModules().size(), 3u);
}

// The GEMM kernel: 5 storage buffers at set 0, bindings 0..4; a 16-byte
// push-constant block (ShFitProjectConstants); 16×16 invocations (from
// LocalSizeId, which glslang emits for Vulkan 1.3); two 16×64 float tiles.
TEST(SpirvReflect, ShFitProject) {
  const ShaderReflection r = reflectSpirv(shaders::spirv("sh_fit_project"));
  EXPECT_EQ(r.stage, VK_SHADER_STAGE_COMPUTE_BIT);
  EXPECT_EQ(r.entryPoint, "main");
  EXPECT_EQ(r.localSize, (std::array<std::uint32_t, 3>{BTF_SH_FIT_PROJECT_LOCAL_X, BTF_SH_FIT_PROJECT_LOCAL_Y, 1}));
  EXPECT_EQ(r.pushConstantSize, sizeof(shaders::ShFitProjectConstants));
  EXPECT_EQ(r.workgroupMemoryBytes,
            4u * BTF_SH_FIT_TILE_DEPTH * (BTF_SH_FIT_MAX_COEFFS + BTF_SH_FIT_TILE_COLUMNS));
  ASSERT_EQ(r.bindings.size(), 5u);
  const char* names[] = {"Projection", "Weights", "Samples", "Rotated", "Energy"};
  for (std::uint32_t i = 0; i < 5; ++i) {
    EXPECT_EQ(r.bindings[i].set, 0u);
    EXPECT_EQ(r.bindings[i].binding, i);
    EXPECT_EQ(r.bindings[i].type, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    EXPECT_EQ(r.bindings[i].count, 1u);
    EXPECT_EQ(r.bindings[i].name, names[i]);
  }
}

TEST(SpirvReflect, EvalTestKernel) {
  const ShaderReflection r = reflectSpirv(shaders::spirv("sh_eval_test"));
  EXPECT_EQ(r.localSize, (std::array<std::uint32_t, 3>{BTF_SH_EVAL_LOCAL_X, 1, 1}));
  EXPECT_EQ(r.pushConstantSize, sizeof(shaders::ShEvalTestConstants));
  EXPECT_EQ(r.workgroupMemoryBytes, 0u);
  ASSERT_EQ(r.bindings.size(), 2u);
}

TEST(SpirvReflect, RejectsGarbage) {
  const std::uint32_t notSpirv[] = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(reflectSpirv(notSpirv), btf::Error);
  const std::uint32_t truncated[] = {0x07230203u, 0x00010600u, 0, 10, 0, (9u << 16) | 17u};
  EXPECT_THROW(reflectSpirv(truncated), btf::Error);
}

using PipelineTest = testing::GpuTest;

TEST_F(PipelineTest, DispatchChecksPushConstantsAndBindings) {
  ComputePipeline pipeline = createComputePipeline(context(), "sh_eval_test");
  EXPECT_EQ(pipeline.reflection.bindings.size(), 2u);
  Buffer a = createBuffer(context(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  // The checks run before anything is recorded, so no command buffer is needed.
  const std::uint32_t tooSmall = 1;
  EXPECT_THROW(dispatch(VK_NULL_HANDLE, pipeline, 1, 1, tooSmall, {a, a}), btf::Error);
  const shaders::ShEvalTestConstants constants{1, 1, 0, 0};
  EXPECT_THROW(dispatch(VK_NULL_HANDLE, pipeline, 1, 1, constants, {a}), btf::Error);
  EXPECT_THROW(dispatch(VK_NULL_HANDLE, pipeline, 1u << 31, 1, constants, {a, a}), btf::Error);
  destroyBuffer(context(), a);
  destroyPipeline(context(), pipeline);
}

}  // namespace
}  // namespace btf::compute
