// `btftile compress --device gpu` against the CPU path for every synthetic
// preset: the same SH-BTF within a stated tolerance, no validation message.
#include "compute/gpu_fit_backend.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/shbtf.h"
#include "tests/gpu/gpu_test.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace btf::compute::testing {
namespace {

class CompressGpuTest : public GpuTest {};

TEST_F(CompressGpuTest, MatchesTheCpuPathForEveryPreset) {
  const auto dir = std::filesystem::temp_directory_path() / ("btftile_gpu_compress_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ContextOptions options;
  options.log = log_;
  auto created = Context::create(options);
  ASSERT_TRUE(created.ok()) << created.error();
  GpuFitBackend gpu(std::move(created).value());
  engine::CpuFitBackend cpu;
  // One backend for every run, at changing bands: each compression's fitters
  // are new objects (possibly at a freed fitter's address), so the backend
  // must not serve a stale upload.
  int run = 0;
  for (const std::string& preset : engine::syntheticPresetNames()) {
    const int bands = 3 + run++ % 3;
    const engine::SyntheticSource source(
        engine::SyntheticBtf::fromSpec({{"preset", preset}, {"size", 10}, {"seed", 2}}),
        engine::DirectionSet::ubo2003(), engine::DirectionSet::ubo2003());
    engine::CompressOptions opts;
    opts.lightBands = opts.viewBands = bands;
    opts.quiet = true;
    opts.heldOutDirections = 20;
    const auto a = engine::compressBtf(source, dir / "cpu.shbtf", opts, cpu);
    const auto b = engine::compressBtf(source, dir / "gpu.shbtf", opts, gpu);
    // The error reports agree closely...
    EXPECT_NEAR(b.train.rmse, a.train.rmse, 1e-3 * a.train.rmse + 1e-6) << preset << " at " << bands << " bands";
    EXPECT_NEAR(b.heldOut.rmseQuantized, a.heldOut.rmseQuantized, 2e-2 * a.heldOut.rmseQuantized + 1e-6) << preset;
    EXPECT_LE(b.lightStats.maxNormRatio, 1 + 1e-4) << preset;
    // ...and so do the reconstructions from the two files. Tolerance: the
    // mean |difference| over texels × training directions within 1e-3 of the
    // peak value (a coefficient may land one quantization level apart).
    const engine::ShBtf fa = engine::loadShBtf(dir / "cpu.shbtf");
    const engine::ShBtf fb = engine::loadShBtf(dir / "gpu.shbtf");
    double sum = 0, worst = 0;
    int count = 0;
    for (int y = 0; y < 10; y += 3)
      for (int x = 0; x < 10; x += 3)
        for (std::size_t l = 0; l < 81; l += 4)
          for (std::size_t v = 0; v < 81; v += 4) {
            const auto& light = source.lights()[l].vector();
            const auto& view = source.views()[v].vector();
            const float d = (fa.evaluate(x, y, light, view) - fb.evaluate(x, y, light, view)).cwiseAbs().maxCoeff();
            sum += d;
            worst = std::max(worst, static_cast<double>(d));
            ++count;
          }
    EXPECT_LE(sum / count, 1e-3 * a.peakValue) << preset << ": worst " << worst << ", peak " << a.peakValue;
  }
  EXPECT_EQ(log_->count(), 0u) << joinMessages(*log_);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace btf::compute::testing
