// GpuShFitter against the CPU reference ShFitter<float>.
#include "compute/sh_fit_gpu.h"
#include "engine/sh/basis.h"
#include "engine/sh/fit.h"
#include "gpu_test.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace btf::compute {
namespace {

using engine::FitMode;
using engine::ShFitter;

// UBO2003's 81 directions: θ = 0, 15, ..., 75° with 1, 6, 12, 18, 20, 24
// azimuths, equally spaced from φ = 0.
std::vector<Eigen::Vector3d> ubo2003Directions() {
  const int azimuths[] = {1, 6, 12, 18, 20, 24};
  std::vector<Eigen::Vector3d> dirs;
  for (int ring = 0; ring < 6; ++ring)
    for (int a = 0; a < azimuths[ring]; ++a)
      dirs.push_back(engine::directionFromAngles(ring * 15.0 * std::numbers::pi / 180,
                                                 a * 2 * std::numbers::pi / azimuths[ring]));
  return dirs;
}

std::vector<Eigen::Vector3d> randomHemisphere(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> dirs;
  while (static_cast<int>(dirs.size()) < count) {
    Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
    if (v.norm() < 1e-3) continue;
    v.z() = std::abs(v.z());
    dirs.push_back(v.normalized());
  }
  return dirs;
}

// Random solid angles summing to 2π (so E is a weighted sum, not a mean).
std::vector<double> randomSolidAngles(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.5, 1.5);
  std::vector<double> w(count);
  double sum = 0;
  for (double& x : w) sum += x = uniform(rng);
  for (double& x : w) x *= 2 * std::numbers::pi / sum;
  return w;
}

// BTF-like columns: a smooth lobe plus noise, some all zero (E = 0, c = 0
// under CLS), some pure noise (LS blows up on them, CLS constrains them).
std::vector<float> randomSamples(const std::vector<Eigen::Vector3d>& dirs, std::int64_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  const auto m = static_cast<std::int64_t>(dirs.size());
  std::vector<float> f(static_cast<std::size_t>(m * n));
  for (std::int64_t j = 0; j < n; ++j) {
    const int kind = static_cast<int>(j % 7);
    const Eigen::Vector3d lobe = Eigen::Vector3d(uniform(rng) - 0.5, uniform(rng) - 0.5, 1).normalized();
    const float gain = 2 * uniform(rng), noise = kind == 6 ? 1.0f : 0.05f * uniform(rng);
    for (std::int64_t s = 0; s < m; ++s) {
      float value = 0;
      if (kind != 5) value = gain * static_cast<float>(std::pow(std::max(0.0, lobe.dot(dirs[static_cast<std::size_t>(s)])), 8)) + noise * uniform(rng);
      f[static_cast<std::size_t>(j * m + s)] = value;
    }
  }
  return f;
}

// Tolerance, per column j: |c_gpu − c_cpu| <= 1e-4·max_i |c_cpu,ij| + 1e-6.
// Both sides compute B' in float with different summation orders and the GPU
// runs the λ search in float (the CPU in double); differences are ~1e-6
// relative, so 1e-4 leaves headroom while still catching any wrong λ.
//
// Least squares on an ill-conditioned set (UBO2003 has κ ~ 1e7 at 5 bands and
// is rank deficient beyond) divides the rounding error of each b'_i by Λ_i,
// so for LS the tolerance adds the first-order rounding bound of a float dot
// product of length M on both sides:
//   2·M·2⁻²⁴ · max_r Σ_i |Q_ri| · Σ_s |P_is F_sj| / Λ_i   (Λ_i > 0).
// (CLS keeps the strict tolerance: there λ bounds the amplification, and a
// wrong λ must not hide behind a loose bound.)
std::vector<double> lsRoundingBound(const ShFitter<float>& fitter, const std::vector<float>& samples, std::int64_t n) {
  const Eigen::MatrixXd p = fitter.projection().cast<double>().cwiseAbs();
  const Eigen::MatrixXd q = fitter.eigenvectors().cast<double>().cwiseAbs();
  const Eigen::VectorXd lambda = fitter.eigenvalues().cast<double>();
  const int m = fitter.samples();
  const Eigen::Map<const Eigen::MatrixXf> f(samples.data(), m, n);
  Eigen::MatrixXd dot = p * f.cast<double>().cwiseAbs();  // k × n: Σ_s |P_is F_sj|
  for (int i = 0; i < fitter.coefficients(); ++i)
    dot.row(i) = lambda(i) > 0 ? (dot.row(i) / lambda(i)).eval() : Eigen::RowVectorXd::Zero(n).eval();
  const Eigen::MatrixXd perCoefficient = q * dot;
  std::vector<double> bound(static_cast<std::size_t>(n));
  for (std::int64_t j = 0; j < n; ++j)
    bound[static_cast<std::size_t>(j)] = 2.0 * m * std::ldexp(1.0, -24) * perCoefficient.col(j).maxCoeff();
  return bound;
}

void expectSameFit(const std::vector<float>& cpu, const std::vector<float>& gpu, int k, std::int64_t n,
                   const std::string& what, const std::vector<double>* roundingBound = nullptr) {
  ASSERT_EQ(cpu.size(), gpu.size());
  double worstRatio = 0;
  for (std::int64_t j = 0; j < n; ++j) {
    double scale = 0;
    for (int i = 0; i < k; ++i) scale = std::max(scale, std::abs(double(cpu[static_cast<std::size_t>(j * k + i)])));
    const double tolerance =
        1e-4 * scale + 1e-6 + (roundingBound ? (*roundingBound)[static_cast<std::size_t>(j)] : 0.0);
    for (int i = 0; i < k; ++i) {
      const std::size_t at = static_cast<std::size_t>(j * k + i);
      const double diff = std::abs(double(gpu[at]) - double(cpu[at]));
      worstRatio = std::max(worstRatio, diff / tolerance);
      ASSERT_LE(diff, tolerance) << what << ": column " << j << " coefficient " << i << " cpu " << cpu[at]
                                 << " gpu " << gpu[at];
    }
  }
  std::printf("%s: worst |diff| / tolerance = %.3f\n", what.c_str(), worstRatio);
}

struct DirectionSet {
  const char* name;
  std::vector<Eigen::Vector3d> dirs;
  std::vector<double> solidAngles;
};

std::vector<DirectionSet> directionSets() {
  std::vector<DirectionSet> sets;
  sets.push_back({"UBO2003", ubo2003Directions(), {}});
  std::vector<Eigen::Vector3d> random = randomHemisphere(120, 7);
  sets.push_back({"random120", random, randomSolidAngles(random.size(), 8)});
  return sets;
}

using ShFitGpuTest = testing::GpuTest;

// Every band count, both modes, both direction sets; n = 333 is not a
// multiple of the 64-column tile.
TEST_F(ShFitGpuTest, MatchesCpuFitter) {
  const std::int64_t n = 333;
  for (const DirectionSet& set : directionSets()) {
    const std::vector<float> samples = randomSamples(set.dirs, n, 11);
    for (FitMode mode : {FitMode::Cls, FitMode::LeastSquares}) {
      for (int bands = 2; bands <= GpuShFitter::kMaxBands; ++bands) {
        const ShFitter<float> cpuFitter(bands, set.dirs, set.solidAngles, mode);
        const GpuShFitter gpuFitter(context(), cpuFitter);
        const int k = cpuFitter.coefficients();
        std::vector<float> cpu(static_cast<std::size_t>(k * n)), gpu(cpu.size(), -1.0f);
        cpuFitter.fit(samples.data(), n, cpu.data());
        gpuFitter.fit(samples.data(), n, gpu.data());
        const bool ls = mode == FitMode::LeastSquares;
        const std::vector<double> bound = ls ? lsRoundingBound(cpuFitter, samples, n) : std::vector<double>();
        expectSameFit(cpu, gpu, k, n,
                      fmt::format("{} {} bands {} ({})", set.name, engine::fitModeName(mode), bands,
                                  cpuFitter.conditioning().describe()),
                      ls ? &bound : nullptr);
      }
    }
  }
}

// Chunking and buffer reuse: a budget of ~100 columns forces several chunks,
// and one fitter serves calls of different sizes, n = 1 included.
void checkChunking(Context& context, const char* label) {
  const DirectionSet set = directionSets()[0];
  const ShFitter<float> cpuFitter(5, set.dirs, set.solidAngles, FitMode::Cls);
  const std::size_t m = set.dirs.size(), k = 25;
  const GpuShFitter gpuFitter(context, cpuFitter, 100 * 4 * (2 * m + 3 * k + 1));
  EXPECT_LT(gpuFitter.chunkColumns(), 1000);
  for (std::int64_t n : {1037, 1, 200, 64}) {
    const std::vector<float> samples = randomSamples(set.dirs, n, static_cast<std::uint32_t>(n));
    std::vector<float> cpu(k * static_cast<std::size_t>(n)), gpu(cpu.size(), -1.0f);
    cpuFitter.fit(samples.data(), n, cpu.data());
    gpuFitter.fit(samples.data(), n, gpu.data());
    expectSameFit(cpu, gpu, static_cast<int>(k), n, fmt::format("{} n = {}", label, n));
  }
  gpuFitter.fit(nullptr, 0, nullptr);  // n = 0 is a no-op, as on the CPU
}

TEST_F(ShFitGpuTest, ChunksAndReusesBuffers) { checkChunking(context(), "chunked"); }

// The same through the staging copies a discrete GPU needs.
TEST_F(ShFitGpuTest, ChunksThroughStagingBuffers) {
  createContext(/*forceStaging=*/true);
  ASSERT_NE(context_, nullptr);
  ASSERT_FALSE(context().unifiedMemory());
  checkChunking(context(), "chunked, staging");
}

TEST_F(ShFitGpuTest, RejectsTooManyBands) {
  const ShFitter<float> cpuFitter(9, ubo2003Directions(), {}, FitMode::Cls);
  EXPECT_THROW(GpuShFitter(context(), cpuFitter), btf::Error);
}

// Not a test but a timing table (run with --gtest_also_run_disabled_tests):
// k = 25 (5 bands), M = 81 (UBO2003), n = 1e6 functions.
TEST_F(ShFitGpuTest, DISABLED_Timing) {
  const std::int64_t n = 1000000;
  const DirectionSet set = directionSets()[0];
  const std::vector<float> samples = randomSamples(set.dirs, n, 3);
  const ShFitter<float> cpuFitter(5, set.dirs, set.solidAngles, FitMode::Cls);
  const GpuShFitter gpuFitter(context(), cpuFitter);
  std::vector<float> cpu(25 * static_cast<std::size_t>(n)), gpu(cpu.size());
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  gpuFitter.fit(samples.data(), 64, gpu.data());  // warm-up: buffers and pipeline caches
  const auto t0 = Clock::now();
  cpuFitter.fit(samples.data(), n, cpu.data());
  const auto t1 = Clock::now();
  gpuFitter.fit(samples.data(), n, gpu.data());
  const auto t2 = Clock::now();
  std::printf("| fit k=25 M=81 n=1e6 | %s | seconds |\n|---|---|---|\n", context().deviceInfo().name.c_str());
  std::printf("| CPU ShFitter<float> | | %.3f |\n| GpuShFitter (chunk %lld) | | %.3f |\n", seconds(t1 - t0),
              static_cast<long long>(gpuFitter.chunkColumns()), seconds(t2 - t1));
  expectSameFit(cpu, gpu, 25, n, "timing run");
}

}  // namespace
}  // namespace btf::compute
