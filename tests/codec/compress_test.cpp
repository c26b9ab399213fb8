// Compression end to end on small synthetic BTFs: accuracy at training and
// held-out directions, streaming in row blocks, determinism, file errors.
#include "engine/btf/raw_btf.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/coefficient_store.h"
#include "engine/codec/compressor.h"
#include "engine/codec/quantize.h"
#include "engine/codec/shbtf.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace btf::engine {
namespace {

std::filesystem::path tempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("btftile_codec_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

SyntheticSource smallSource(const std::string& preset, int size) {
  return SyntheticSource(SyntheticBtf::fromSpec({{"preset", preset}, {"size", size}, {"seed", 3}}),
                         DirectionSet::ubo2003(), DirectionSet::ubo2003());
}

CompressOptions quietOptions(int bands) {
  CompressOptions options;
  options.lightBands = bands;
  options.viewBands = bands;
  options.quiet = true;
  options.heldOutDirections = 50;
  return options;
}

TEST(Compress, ReconstructsTrainingDirectionsAndReportsHeldOut) {
  const auto dir = tempDir();
  const SyntheticSource source = smallSource("wrinkles", 12);
  CpuFitBackend cpu;
  const CompressReport report = compressBtf(source, dir / "w.shbtf", quietOptions(5), cpu);
  EXPECT_EQ(report.evalTexels, 144);
  EXPECT_GT(report.train.samples, 0u);
  EXPECT_GT(report.heldOut.samples, 0u);
  EXPECT_LE(report.lightStats.maxNormRatio, 1 + 1e-5);
  EXPECT_LE(report.viewStats.maxNormRatio, 1 + 1e-5);
  EXPECT_GE(report.train.rmseQuantized, report.train.rmse * 0.999);
  // SH at 5 bands is smooth: a relative error well below the signal.
  EXPECT_LT(report.train.rmse, 0.25 * report.peakValue);
  EXPECT_TRUE(std::isfinite(report.heldOut.rmse));

  const ShBtf shbtf = loadShBtf(dir / "w.shbtf");
  EXPECT_EQ(shbtf.shape().width, 12);
  EXPECT_EQ(shbtf.shape().lightBands, 5);
  EXPECT_EQ(shbtf.metadata().at("fit"), "cls");
  // The file's reconstruction is the quantized one the report measured.
  std::vector<float> row(source.floatsPerRow());
  source.readRows(4, 5, row.data());
  double err = 0;
  int n = 0;
  for (int l = 0; l < 81; l += 7)
    for (int v = 0; v < 81; v += 5) {
      const Eigen::Vector3f value =
          shbtf.evaluate(6, 4, source.lights()[static_cast<std::size_t>(l)].vector(), source.views()[static_cast<std::size_t>(v)].vector());
      for (int c = 0; c < 3; ++c) {
        const double truth = row[((6 * 3 + c) * 81 + v) * 81 + l];
        err += (value[c] - truth) * (value[c] - truth);
        ++n;
      }
    }
  EXPECT_LT(std::sqrt(err / n), 3 * report.train.rmseQuantized + 1e-3);
}

TEST(Compress, SmallMemoryBudgetGivesTheSameBytes) {
  const auto dir = tempDir();
  const SyntheticSource source = smallSource("holes", 24);
  CpuFitBackend cpu;
  CompressOptions wide = quietOptions(4), narrow = quietOptions(4);
  narrow.memoryBudget = 128ull << 20;  // a few rows per block
  const CompressReport a = compressBtf(source, dir / "a.shbtf", wide, cpu);
  const CompressReport b = compressBtf(source, dir / "b.shbtf", narrow, cpu);
  EXPECT_EQ(a.blockRows, 24);
  EXPECT_LT(b.blockRows, 24);
  // (Compared as booleans: gtest would print megabytes of file on failure.)
  EXPECT_TRUE(readBytes(dir / "a.shbtf") == readBytes(dir / "b.shbtf")) << "bytes depend on the block size";
  // And a second run gives the same bytes again (determinism).
  compressBtf(source, dir / "c.shbtf", wide, cpu);
  EXPECT_TRUE(readBytes(dir / "a.shbtf") == readBytes(dir / "c.shbtf")) << "two runs differ";
}

// A source that forwards to another but reads whole rows only (the row-block
// path), or fails its range reads from texel-channel `failAt` on.
class RowsOnly final : public BtfSource {
public:
  RowsOnly(const BtfSource& inner, bool ranges, std::uint64_t failAt = ~0ull)
      : inner_(inner), ranges_(ranges), failAt_(failAt) {}
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  const DirectionSet& lights() const override { return inner_.lights(); }
  const DirectionSet& views() const override { return inner_.views(); }
  void readRows(int y0, int y1, float* out) const override { inner_.readRows(y0, y1, out); }
  bool readsRanges() const override { return ranges_; }
  void readRange(std::uint64_t first, std::uint64_t count, float* out) const override {
    if (first + count > failAt_ * 81 * 81) fail("test source: read error at float {}", first);
    inner_.readRange(first, count, out);
  }
  std::string description() const override { return inner_.description(); }
  std::shared_ptr<const SyntheticBtf> synthetic() const override { return inner_.synthetic(); }
  nlohmann::json info() const override { return inner_.info(); }

private:
  const BtfSource& inner_;
  bool ranges_;
  std::uint64_t failAt_;
};

TEST(Compress, StreamedRangeReadsGiveTheSameBytesAsRowBlocks) {
  const auto dir = tempDir();
  writeRawBtf(dir / "s.btfraw", smallSource("wrinkles", 8), SampleType::U8, nullptr);
  const auto raw = RawBtfSource::open(dir / "s.btfraw");
  ASSERT_TRUE(raw->readsRanges());
  CpuFitBackend cpu;
  const CompressReport streamed = compressBtf(*raw, dir / "streamed.shbtf", quietOptions(5), cpu);
  const CompressReport rows = compressBtf(RowsOnly(*raw, false), dir / "rows.shbtf", quietOptions(5), cpu);
  EXPECT_TRUE(readBytes(dir / "streamed.shbtf") == readBytes(dir / "rows.shbtf")) << "streaming changed the bytes";
  EXPECT_EQ(streamed.lightStats.functions, rows.lightStats.functions);
  EXPECT_DOUBLE_EQ(streamed.viewStats.maxNormRatio, rows.viewStats.maxNormRatio);
  EXPECT_GT(streamed.secondsRead, 0);

  // A read error inside the parallel fit comes back as the reader's btf::Error.
  try {
    compressBtf(RowsOnly(*raw, true, 100), dir / "failed.shbtf", quietOptions(3), cpu);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("read error"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "failed.shbtf"));
}

TEST(Compress, TooSmallBudgetIsAClearError) {
  const SyntheticSource source = smallSource("holes", 8);
  CompressOptions options = quietOptions(4);
  options.memoryBudget = 1 << 20;
  CpuFitBackend cpu;
  try {
    compressBtf(source, tempDir() / "x.shbtf", options, cpu);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--mem"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(tempDir() / "x.shbtf"));
}

TEST(CoefficientStore, SpillsToAFileWithTheSameContents) {
  CoefficientStore memory(10, 4, 1 << 20, tempDir());
  CoefficientStore file(10, 4, 0, tempDir());
  EXPECT_TRUE(memory.inMemory());
  EXPECT_FALSE(file.inMemory());
  std::vector<float> rows(20);
  for (int i = 0; i < 20; ++i) rows[static_cast<std::size_t>(i)] = 0.5f * i;
  memory.writeRows(1, 2, rows);
  file.writeRows(1, 2, rows);
  std::vector<float> a(20), b(20);
  memory.readRows(1, 2, a);
  file.readRows(1, 2, b);
  EXPECT_EQ(a, rows);
  EXPECT_EQ(b, rows);
}

TEST(Quantize, ErrorIsAtMostHalfAStep) {
  LayerRange range(3);
  const std::vector<float> values = {0.0f, -1.0f, 5.0f, 1.0f, 2.0f, 5.0f, 0.25f, 0.5f, 5.0f};
  range.update(values);
  for (int bits : {1, 4, 8}) {
    const LayerQuantization q = LayerQuantization::fromRange(range, bits);
    std::vector<std::uint8_t> codes(values.size());
    std::vector<float> back(values.size());
    q.quantize(values, codes);
    q.dequantize(codes, back);
    for (std::size_t i = 0; i < values.size(); ++i)
      EXPECT_LE(std::abs(back[i] - values[i]), 0.5f * q.scale[i % 3] + 1e-6f) << bits << " bits";
    EXPECT_EQ(back[2], 5.0f);  // a constant layer is exact
  }
}

TEST(ShBtfFile, BadFilesNameTheFile) {
  const auto dir = tempDir();
  const SyntheticSource source = smallSource("wrinkles", 8);
  CpuFitBackend cpu;
  compressBtf(source, dir / "ok.shbtf", quietOptions(3), cpu);
  const std::string bytes = readBytes(dir / "ok.shbtf");
  auto expectError = [&](const std::string& content, const std::string& what) {
    const auto path = dir / "bad.shbtf";
    std::ofstream(path, std::ios::binary) << content;
    try {
      loadShBtf(path);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.shbtf"), std::string::npos) << e.what();
    }
  };
  expectError(bytes.substr(0, bytes.size() - 10), "truncated");
  expectError(bytes + "xx", "trailing bytes");
  expectError("NOTSHBTF" + bytes.substr(8), "bad magic");
  expectError(bytes.substr(0, 20), "truncated header");
}

}  // namespace
}  // namespace btf::engine
