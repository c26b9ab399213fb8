// Feature mask PNGs (issue #7 part 1: segmentations are saved as masks): a
// whole-exemplar 0/255 grey image round-trips to the same feature, and a
// missing, truncated or wrongly sized file fails with a message naming it.
#include "engine/edit/segmentation.h"

#include "engine/util/error.h"
#include "edit_test_data.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <fstream>
#include <iterator>

namespace btf::engine {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(MaskFile, RoundTripsAndNamesTheFeatureAfterTheFile) {
  const testing::TempFolder folder("btftile-mask-file");
  FeatureMask f = paintFeature(testing::named("spot"), 10, 4, 3, true, 24, 16);
  f = paintFeature(f, 20, 13, 1, true, 24, 16);
  const auto path = folder.path / "spot.png";
  saveFeatureMask(path, f, 24, 16);
  EXPECT_EQ(loadFeatureMask(path), f);
  EXPECT_EQ(loadFeatureMask(path, 24, 16), f);
  // The file is the whole exemplar, 0/255 grey, one channel.
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 24);
  EXPECT_EQ(in->spec().height, 16);
  EXPECT_EQ(in->spec().nchannels, 1);
  std::vector<std::uint8_t> pixels(24 * 16);
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, pixels.data()));
  EXPECT_EQ(pixels[4 * 24 + 10], 255);
  EXPECT_EQ(pixels[0], 0);
  // No temporary file is left beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path), std::filesystem::directory_iterator{}), 1);
  // An empty feature round-trips too.
  saveFeatureMask(folder.path / "none.png", testing::named("none"), 8, 8);
  EXPECT_EQ(loadFeatureMask(folder.path / "none.png"), testing::named("none"));
}

TEST(MaskFile, ErrorsNameTheFile) {
  const testing::TempFolder folder("btftile-mask-file-errors");
  const auto missing = folder.path / "missing.png";
  EXPECT_NE(errorOf([&] { loadFeatureMask(missing); }).find(missing.string()), std::string::npos);

  const auto good = folder.path / "good.png";
  saveFeatureMask(good, paintFeature(testing::named("good"), 30, 30, 12, true, 64, 64), 64, 64);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const auto truncated = folder.path / "truncated.png";
  for (std::size_t cut : {bytes.size() / 2, std::size_t{24}, bytes.size() - 1}) {  // pixels, header, IEND
    std::ofstream(truncated, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
    const std::string message = errorOf([&] { loadFeatureMask(truncated); });
    EXPECT_NE(message.find(truncated.string()), std::string::npos) << cut << ": " << message;
    EXPECT_NE(message.find("truncated"), std::string::npos) << cut << ": " << message;
  }

  const std::string size = errorOf([&] { loadFeatureMask(good, 32, 64); });
  EXPECT_NE(size.find(good.string()), std::string::npos) << size;
  EXPECT_NE(size.find("64×64"), std::string::npos) << size;

  const auto noFolder = folder.path / "no" / "such.png";
  const std::string write = errorOf([&] { saveFeatureMask(noFolder, testing::named("x"), 8, 8); });
  EXPECT_NE(write.find(noFolder.string()), std::string::npos) << write;
  // A box that does not fit the exemplar cannot be saved.
  const FeatureMask big = paintFeature(testing::named("big"), 10, 10, 2, true, 16, 16);
  EXPECT_NE(errorOf([&] { saveFeatureMask(folder.path / "big.png", big, 8, 8); }).find("big.png"), std::string::npos);
}

}  // namespace
}  // namespace btf::engine
