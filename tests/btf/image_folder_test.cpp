#include "engine/btf/image_folder.h"
#include "engine/util/error.h"
#include "test_helpers.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace btf::engine {
namespace {

using testing::PatternSource;
using testing::ScratchDir;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(UboImageName, ParsesTheKnownVariants) {
  auto a = parseUboImageName("00162 tl015 pl060 tv000 pv000.jpg");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->light, (Direction{15, 60}));
  EXPECT_EQ(a->view, (Direction{0, 0}));
  auto b = parseUboImageName("tl075_pl352.5_tv030_pv120.png");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->light, (Direction{75, 352.5}));
  EXPECT_EQ(b->view, (Direction{30, 120}));
  auto c = parseUboImageName("tl045_pl090.exr", "tv060_pv018");  // per-view folder
  ASSERT_TRUE(c);
  EXPECT_EQ(c->view, (Direction{60, 18}));
  EXPECT_FALSE(parseUboImageName("tl045_pl090.exr", "images"));
  EXPECT_FALSE(parseUboImageName("holiday.jpg"));
  EXPECT_EQ(uboImageName({15, 60}, {0, 0}), "tl015_pl060_tv000_pv000.png");
  EXPECT_EQ(uboImageName({52.5, -172.5}, {7.5, 360}), "tl052.5_pl187.5_tv007.5_pv000.png");
}

TEST(ImageFolder, RoundTripThroughWriteUboFolder) {
  ScratchDir dir("ubo_roundtrip");
  const PatternSource src(9, 5, testing::smallSet(), DirectionSet("views", {{0, 0}, {45, 90}, {75, 7.5}}));
  const auto folder = dir / "ubo";
  writeUboFolder(folder, src, nullptr);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), {}), 21);
  const auto ref = testing::readAll(src);
  for (const std::uint64_t budget : {std::uint64_t{1} << 30, std::uint64_t{0}}) {  // cached, then re-read per block
    const auto back = ImageFolderSource::open(folder, budget);
    EXPECT_EQ(back->cached(), budget > 0);
    ASSERT_EQ(back->width(), 9);
    ASSERT_EQ(back->height(), 5);
    ASSERT_EQ(back->lights().size(), 7u);
    ASSERT_EQ(back->views().size(), 3u);
    // The folder's sets come from the names, in ring order; map them back.
    std::vector<std::size_t> lightMap, viewMap;
    for (const auto& d : src.lights().directions()) lightMap.push_back(static_cast<std::size_t>(back->lights().find(d)));
    for (const auto& d : src.views().directions()) viewMap.push_back(static_cast<std::size_t>(back->views().find(d)));
    const auto got = testing::readAll(*back);
    float worst = 0;
    for (int t = 0; t < 45; ++t)
      for (int c = 0; c < 3; ++c)
        for (std::size_t v = 0; v < 3; ++v)
          for (std::size_t l = 0; l < 7; ++l) {
            const float a = ref[((static_cast<std::size_t>(t) * 3 + c) * 3 + v) * 7 + l];
            const float b = got[((static_cast<std::size_t>(t) * 3 + c) * 3 + viewMap[v]) * 7 + lightMap[l]];
            worst = std::max(worst, std::abs(a - b));
          }
    EXPECT_LE(worst, 2.3f * 0.5f / 255.0f);  // half an 8-bit sRGB step at the steepest EOTF slope
  }
  // Writing again replaces the folder atomically (no temp folder left over).
  writeUboFolder(folder, src, nullptr);
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
  EXPECT_NE(openBtf(folder, 1 << 20)->description().find("image folder"), std::string::npos);
}

TEST(ImageFolder, PerViewSubfoldersAndUboNames) {
  ScratchDir dir("ubo_subfolders");
  const auto folder = dir / "MANYFILES";
  std::filesystem::create_directories(folder / "tv000_pv000");
  std::filesystem::create_directories(folder / "tv030_pv090");
  const std::uint8_t pixels[2 * 2 * 3] = {0, 64, 128, 255, 10, 20, 30, 40, 50, 60, 70, 80};
  int index = 0;
  for (const char* view : {"tv000_pv000", "tv030_pv090"})
    for (const char* light : {"tl000 pl000", "tl015 pl060"}) {
      const auto file = folder / view / fmt::format("{:05d} {}.png", index++, light);
      auto out = OIIO::ImageOutput::create(file.string());
      ASSERT_TRUE(out && out->open(file.string(), OIIO::ImageSpec(2, 2, 3, OIIO::TypeDesc::UINT8)));
      ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels));
      out->close();
    }
  const auto s = ImageFolderSource::open(folder, 1 << 20);
  EXPECT_EQ(s->lights().size(), 2u);
  EXPECT_EQ(s->views().size(), 2u);
  const auto v = testing::readAll(*s);
  // Texel (1, 0) channel 0 is code 255 -> 1.0; texel (0, 0) channel 1 is code 64 -> sRGB EOTF.
  EXPECT_FLOAT_EQ(v[((1 * 3 + 0) * 2 + 0) * 2 + 0], 1.0f);
  EXPECT_NEAR(v[((0 * 3 + 1) * 2 + 1) * 2 + 1], std::pow((64 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
}

TEST(ImageFolder, MissingUnparsableAndWrongSizeImagesAreErrors) {
  ScratchDir dir("ubo_errors");
  const PatternSource src(4, 4, DirectionSet("l", {{0, 0}, {30, 0}, {30, 180}}), DirectionSet("v", {{0, 0}, {45, 90}}));
  const auto folder = dir / "set";
  writeUboFolder(folder, src, nullptr);

  const auto victim = folder / uboImageName({30, 180}, {45, 90});
  const std::string saved = testing::readBytes(victim);
  std::filesystem::remove(victim);
  std::string m = errorOf([&] { ImageFolderSource::open(folder, 1 << 20); });
  EXPECT_NE(m.find("set"), std::string::npos) << m;
  EXPECT_NE(m.find("has 2 lights, expected 3"), std::string::npos) << m;
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
  testing::writeBytes(victim, saved);

  testing::writeBytes(folder / "notes_tl01x.png", "x");
  m = errorOf([&] { ImageFolderSource::open(folder, 1 << 20); });
  EXPECT_NE(m.find("notes_tl01x.png"), std::string::npos) << m;
  std::filesystem::remove(folder / "notes_tl01x.png");

  {
    const auto file = folder / uboImageName({0, 0}, {45, 90});
    auto out = OIIO::ImageOutput::create(file.string());
    const std::vector<std::uint8_t> px(5 * 4 * 3, 9);
    ASSERT_TRUE(out && out->open(file.string(), OIIO::ImageSpec(5, 4, 3, OIIO::TypeDesc::UINT8)));
    out->write_image(OIIO::TypeDesc::UINT8, px.data());
    out->close();
  }
  for (std::uint64_t budget : {std::uint64_t{1} << 20, std::uint64_t{0}}) {
    m = errorOf([&] {
      const auto s = ImageFolderSource::open(folder, budget);
      testing::readAll(*s);
    });
    EXPECT_NE(m.find(uboImageName({0, 0}, {45, 90})), std::string::npos) << m;
    EXPECT_NE(m.find("expected 4×4"), std::string::npos) << m;
  }
  EXPECT_FALSE(errorOf([&] { ImageFolderSource::open(dir / "nothing_here", 0); }).empty());
}

}  // namespace
}  // namespace btf::engine
