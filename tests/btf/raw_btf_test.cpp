#include "engine/btf/raw_btf.h"
#include "engine/util/srgb.h"
#include "engine/util/error.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace btf::engine {
namespace {

using testing::PatternSource;
using testing::ScratchDir;

void expectErrorMentions(const std::function<void()>& f, const std::string& a, const std::string& b) {
  try {
    f();
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(a), std::string::npos) << m;
    EXPECT_NE(m.find(b), std::string::npos) << m;
  }
}

TEST(RawBtf, RoundTripF32IsExact) {
  ScratchDir dir("raw_f32");
  const PatternSource src(5, 4, testing::smallSet(), DirectionSet::ubo2003());
  writeRawBtf(dir / "a.btfraw", src, SampleType::F32, nullptr);
  const auto back = openBtf(dir / "a.btfraw", 0);
  EXPECT_EQ(back->width(), 5);
  EXPECT_EQ(back->height(), 4);
  EXPECT_EQ(back->lights().directions(), src.lights().directions());
  EXPECT_EQ(back->views().name(), "ubo2003");
  EXPECT_EQ(testing::readAll(*back), testing::readAll(src));
  // Partial row blocks read the same samples.
  std::vector<float> rows(back->floatsPerRow() * 2);
  back->readRows(1, 3, rows.data());
  const auto all = testing::readAll(src);
  EXPECT_TRUE(std::equal(rows.begin(), rows.end(), all.begin() + static_cast<std::ptrdiff_t>(back->floatsPerRow())));
}

TEST(RawBtf, RoundTripF16AndU8WithinQuantisation) {
  ScratchDir dir("raw_q");
  const PatternSource src(6, 3, testing::smallSet(), testing::smallSet());
  const auto ref = testing::readAll(src);
  writeRawBtf(dir / "h.btfraw", src, SampleType::F16, nullptr);
  const auto h = testing::readAll(*openBtf(dir / "h.btfraw", 0));
  for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(h[i], ref[i], ref[i] * 1e-3f);  // half: 11-bit mantissa

  writeRawBtf(dir / "b.btfraw", src, SampleType::U8, nullptr);
  const auto raw = RawBtfSource::open(dir / "b.btfraw");
  const float peak = *std::max_element(ref.begin(), ref.end());
  EXPECT_FLOAT_EQ(raw->scale(), peak);  // u8 scale = the peak of the data
  const auto b = testing::readAll(*raw);
  // Half a code step in sRGB space, through the EOTF's largest slope (≈ 2.28).
  const float tolerance = peak * 2.3f * 0.5f / 255.0f;
  float worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::abs(b[i] - ref[i]));
  EXPECT_LE(worst, tolerance);
  EXPECT_GT(worst, 0.0f);
}

TEST(RawBtf, SizeMismatchErrorsNameTheFile) {
  ScratchDir dir("raw_bad");
  const PatternSource src(4, 4, testing::smallSet(), testing::smallSet());
  const auto path = dir / "c.btfraw";
  writeRawBtf(path, src, SampleType::F32, nullptr);
  const std::string bytes = testing::readBytes(path);

  testing::writeBytes(dir / "truncated.btfraw", bytes.substr(0, bytes.size() - 1));
  expectErrorMentions([&] { RawBtfSource::open(dir / "truncated.btfraw"); }, "truncated.btfraw", "truncated");
  testing::writeBytes(dir / "trailing.btfraw", bytes + "x");
  expectErrorMentions([&] { RawBtfSource::open(dir / "trailing.btfraw"); }, "trailing.btfraw", "trailing");
  testing::writeBytes(dir / "short.btfraw", bytes.substr(0, 30));
  expectErrorMentions([&] { RawBtfSource::open(dir / "short.btfraw"); }, "short.btfraw", "truncated");

  std::string badJson = bytes;
  badJson[12] = '[';  // the JSON object's opening brace
  testing::writeBytes(dir / "header.btfraw", badJson);
  expectErrorMentions([&] { RawBtfSource::open(dir / "header.btfraw"); }, "header.btfraw", "bad header");

  std::string badLayout = bytes;
  const auto at = badLayout.find("y x c view light");
  badLayout.replace(at, 16, "y x c light view");
  testing::writeBytes(dir / "layout.btfraw", badLayout);
  expectErrorMentions([&] { RawBtfSource::open(dir / "layout.btfraw"); }, "layout.btfraw", "layout");
}

TEST(RawBtf, NanSamplesAreRejected) {
  ScratchDir dir("raw_nan");
  const PatternSource src(4, 4, testing::smallSet(), testing::smallSet());
  const auto path = dir / "n.btfraw";
  writeRawBtf(path, src, SampleType::F32, nullptr);
  std::string bytes = testing::readBytes(path);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + bytes.size() - 4 * 10, &nan, 4);  // a sample in the last row
  testing::writeBytes(path, bytes);
  const auto s = RawBtfSource::open(path);
  std::vector<float> rows(s->floatsPerRow());
  EXPECT_NO_THROW(s->readRows(0, 1, rows.data()));
  expectErrorMentions([&] { s->readRows(3, 4, rows.data()); }, "n.btfraw", "NaN");

  // The writer refuses non-finite input.
  const auto producer = [](int, int, float* out) { out[0] = std::numeric_limits<float>::infinity(); };
  expectErrorMentions([&] {
    writeRawBtf(dir / "w.btfraw", 1, 1, DirectionSet("one", {{0, 0}}), DirectionSet("one", {{0, 0}}), producer,
                RawWriteOptions{SampleType::F32, {}, 1 << 20, {}}, nullptr);
  }, "w.btfraw", "inf");
  EXPECT_FALSE(std::filesystem::exists(dir / "w.btfraw"));  // atomic: nothing left behind
}

TEST(RawBtf, DetectedByContentNotExtension) {
  ScratchDir dir("raw_detect");
  const PatternSource src(2, 2, testing::smallSet(), testing::smallSet());
  writeRawBtf(dir / "looks_like.png", src, SampleType::U8, nullptr);
  const auto s = openBtf(dir / "looks_like.png", 0);
  EXPECT_NE(s->description().find("raw container"), std::string::npos);
  testing::writeBytes(dir / "junk.btf", "not a btf at all");
  EXPECT_THROW(openBtf(dir / "junk.btf", 0), Error);
  EXPECT_THROW(openBtf(dir / "missing.btfraw", 0), Error);
}

TEST(RawBtf, SmallMemoryBudgetStreamsRowBlocks) {
  ScratchDir dir("raw_stream");
  const PatternSource src(3, 7, testing::smallSet(), testing::smallSet());
  RawWriteOptions options;
  options.sampleType = SampleType::F32;
  options.memoryBudget = 1;  // one row per block
  int calls = 0;
  writeRawBtf(dir / "s.btfraw", src.width(), src.height(), src.lights(), src.views(),
              [&](int y0, int y1, float* out) { ++calls, src.readRows(y0, y1, out); }, options, nullptr);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(testing::readAll(*openBtf(dir / "s.btfraw", 0)), testing::readAll(src));
}

}  // namespace
}  // namespace btf::engine

namespace btf::engine {
namespace {

TEST(Srgb, TableEncoderMatchesTheFormula) {
  // The 4096-bin encoder must give round(linearToSrgb(v)·255) everywhere.
  for (int i = 0; i <= 200000; ++i) {
    const float v = static_cast<float>(i) / 200000.0f * 1.01f;
    const long expected = std::lround(linearToSrgb(v) * 255.0);
    const double e = linearToSrgb(v) * 255.0;
    if (std::abs(e - std::floor(e) - 0.5) < 1e-4) continue;  // a tie within float precision: either code is right
    ASSERT_EQ(encodeSrgb8(v), expected) << v;
  }
  for (int k = 0; k < 256; ++k) EXPECT_EQ(encodeSrgb8(srgbDecodeTable()[static_cast<std::size_t>(k)]), k);
  EXPECT_EQ(encodeSrgb8(-1.0f), 0);
  EXPECT_EQ(encodeSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace btf::engine
