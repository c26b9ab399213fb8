// shaders/sh_basis.glsl against the CPU reference engine::evalSh.
#include "compute/commands.h"
#include "compute/pipeline.h"
#include "engine/sh/basis.h"
#include "gpu_test.h"
#include "shaders/shared_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace btf::compute {
namespace {

using ShEvalGpuTest = testing::GpuTest;

// 1000 seeded directions over the whole sphere plus the poles and the
// equator's axes, where recurrences and normalisation are most often wrong.
// Tolerance: |GPU − CPU| <= 1e-5 per value (float evaluation of values of
// magnitude <= ~1.1 for bands <= 8).
TEST_F(ShEvalGpuTest, MatchesCpuBasis) {
  std::mt19937 rng(20240611);
  std::normal_distribution<float> normal;
  std::vector<Eigen::Vector3d> dirs = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  while (dirs.size() < 1000) {
    const Eigen::Vector3f v(normal(rng), normal(rng), normal(rng));
    if (v.norm() > 1e-3f) dirs.push_back(v.normalized().cast<double>());
  }
  std::vector<float> xyz;
  for (const Eigen::Vector3d& d : dirs)
    for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(d[c]));

  ComputePipeline pipeline = createComputePipeline(context(), "sh_eval_test");
  const auto count = static_cast<std::uint32_t>(dirs.size());
  Buffer input = createBuffer(context(), xyz.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  Buffer output = createBuffer(context(), std::size_t{count} * BTF_SH_FIT_MAX_COEFFS * 4,
                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  uploadBuffer(context(), input, xyz.data(), xyz.size() * 4);

  for (int bands = 1; bands <= BTF_SH_FIT_MAX_BANDS; ++bands) {
    const int k = bands * bands;
    const shaders::ShEvalTestConstants constants{static_cast<std::uint32_t>(bands), count, 0, 0};
    submitAndWait(context(), [&](VkCommandBuffer cmd) {
      dispatch(cmd, pipeline, count, 1, constants, {input, output});
      hostReadBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
    });
    std::vector<float> gpu(std::size_t{count} * static_cast<std::size_t>(k));
    readbackBuffer(context(), output, gpu.data(), gpu.size() * 4);

    double worst = 0;
    std::vector<double> cpu(static_cast<std::size_t>(k));
    for (std::size_t s = 0; s < dirs.size(); ++s) {
      // The CPU sees the same float-rounded direction as the GPU.
      const Eigen::Vector3d d(xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2]);
      engine::evalSh(bands, d, cpu.data());
      for (int i = 0; i < k; ++i) {
        const double diff = std::abs(gpu[s * static_cast<std::size_t>(k) + static_cast<std::size_t>(i)] - cpu[static_cast<std::size_t>(i)]);
        worst = std::max(worst, diff);
        ASSERT_LE(diff, 1e-5) << "bands " << bands << " direction " << s << " (" << d.transpose()
                              << ") coefficient " << i;
      }
    }
    std::printf("bands %d: max |gpu - cpu| = %.2e\n", bands, worst);
  }
  destroyBuffer(context(), input);
  destroyBuffer(context(), output);
  destroyPipeline(context(), pipeline);
}

}  // namespace
}  // namespace btf::compute
