#pragma once
// UBO2003 / UTIA style BTFs: a folder with one image per (light, view).
//
// Names (angles in degrees, taken from the names, never assumed):
//   "00162 tl015 pl060 tv000 pv000.jpg"   UBO2003 (index prefix allowed)
//   "tl015_pl060_tv000_pv000.png"         UTIA / btftile
//   "tv000_pv000/tl015_pl060[...].exr"    one sub-folder per view (MANYFILES,
//                                         UTIA); the folder gives tv/pv when
//                                         the file name lacks them
// JPEG/PNG (8- or 16-bit) are sRGB-encoded and decoded with the exact sRGB
// EOTF; EXR (half/float) is taken as linear RGB (UTIA's EXRs are XYZ: not
// converted, a known limitation).
#include "engine/btf/btf_source.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace btf {
class Progress;
}

namespace btf::engine {

struct UboImageName {
  Direction light, view;
};

// Angles of an image file name; `folder` is the name of its parent folder
// (used for tv/pv when the file name has only tl/pl). nullopt: not a BTF image name.
std::optional<UboImageName> parseUboImageName(const std::string& fileName, const std::string& folder = {});
// "tl015_pl060_tv000_pv000.png": integer degrees as 3 digits, or one decimal
// ("pl007.5") when the angle is not an integer; φ is written in [0, 360).
std::string uboImageName(const Direction& light, const Direction& view, const std::string& extension = ".png");
// True for .jpg/.jpeg/.png/.exr (any case).
bool isBtfImageFile(const std::filesystem::path& path);

class ImageFolderSource final : public BtfSource {
public:
  // Scans `folder` (and one level of sub-folders), checks that every
  // (light, view) pair has exactly one image of one size, and caches the
  // decoded samples (8-bit codes or half floats) when they fit `memoryBudget`
  // bytes; otherwise readRows re-reads the images' scan lines per block.
  // Throws btf::Error naming the file and the problem.
  static std::unique_ptr<ImageFolderSource> open(const std::filesystem::path& folder, std::uint64_t memoryBudget);

  int width() const override { return width_; }
  int height() const override { return height_; }
  const DirectionSet& lights() const override { return lights_; }
  const DirectionSet& views() const override { return views_; }
  void readRows(int y0, int y1, float* out) const override;
  std::string description() const override;
  nlohmann::json info() const override;

  bool cached() const { return cached_; }

private:
  ImageFolderSource() = default;
  // Decoded rows [y0, y1) of image `index` as RGB floats, linear.
  void readImageRows(std::size_t index, int y0, int y1, std::vector<float>& rgb) const;
  void loadCache();

  std::filesystem::path folder_;
  int width_ = 0, height_ = 0;
  DirectionSet lights_, views_;
  std::vector<std::filesystem::path> files_;  // [view * L + light]
  bool linear_ = false;                       // EXR (linear) vs. integer (sRGB)
  bool floatData_ = false;                    // cached as half: anything but 8-bit
  bool cached_ = false;
  std::vector<std::uint8_t> codes_;           // cache, 8-bit: [image][y][x][c]
  std::vector<Eigen::half> halves_;           // cache, float/16-bit input, linear
};

// Writes `source` as a folder of 8-bit sRGB PNGs named by uboImageName(),
// atomically: into "<folder>.tmp-<pid>" beside it, renamed at the end (an
// existing folder is replaced only then). Linear values are clipped to [0, 1]
// (the format has no scale, as with the real LDR UBO2003 sets). Holds at most
// about `memoryBudget` bytes of 8-bit images, re-reading the source in passes
// over view groups beyond that. `progress` counts images (L·V); may be null.
void writeUboFolder(const std::filesystem::path& folder, const BtfSource& source, Progress* progress,
                    std::uint64_t memoryBudget = 1ull << 30);

}  // namespace btf::engine
