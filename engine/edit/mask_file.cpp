// Feature mask files (paper §3.3: features the user marks on the sample are
// kept between sessions): an 8-bit grey PNG of the whole exemplar, 255 inside
// the feature, 0 outside. Written atomically through a temporary file.
#include "engine/edit/segmentation.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <OpenImageIO/imageio.h>

#include <array>
#include <cstdint>
#include <fstream>

namespace btf::engine {
namespace {

// A PNG's chunk structure must reach IEND inside the file. Checked before
// OpenImageIO decodes it: a cut file gets a precise message, and OIIO 2.4's
// PNG reader, which leaks its error string when libpng long-jumps out of a
// short read, never sees one.
void checkPngStructure(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 8> signature{};
  if (!in.read(reinterpret_cast<char*>(signature.data()), signature.size())) return;  // too short: OIIO says so
  constexpr std::array<unsigned char, 8> kPng = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (signature != kPng) return;  // another format
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(path));
  std::uint64_t at = signature.size();
  while (true) {
    unsigned char head[8];
    if (at + 8 > size || !in.seekg(static_cast<std::streamoff>(at)) || !in.read(reinterpret_cast<char*>(head), 8))
      fail("feature mask {}: truncated PNG: the file ends at byte {} before the IEND chunk", path.string(), size);
    const std::uint64_t length = (std::uint64_t{head[0]} << 24) | (std::uint64_t{head[1]} << 16) |
                                 (std::uint64_t{head[2]} << 8) | head[3];
    const std::string type(reinterpret_cast<const char*>(head + 4), 4);
    if (at + 12 + length > size)
      fail("feature mask {}: truncated PNG: chunk '{}' at byte {} needs {} bytes, the file ends at byte {}",
           path.string(), type, at, 12 + length, size);
    if (type == "IEND") return;
    at += 12 + length;
  }
}

}  // namespace

void saveFeatureMask(const std::filesystem::path& path, const FeatureMask& feature, int exemplarWidth,
                     int exemplarHeight) {
  const std::string name = path.string();
  std::vector<std::uint8_t> pixels;
  try {
    pixels = fullMask(feature, exemplarWidth, exemplarHeight);
  } catch (const Error& e) {
    fail("cannot write {}: {}", name, e.what());
  }
  for (std::uint8_t& p : pixels) p = p ? 255 : 0;
  if (path.has_parent_path() && !std::filesystem::exists(path.parent_path()))
    fail("cannot write {}: folder {} does not exist", name, path.parent_path().string());
  const std::filesystem::path temp = tempPathFor(path);
  auto out = OIIO::ImageOutput::create(name);
  if (!out) fail("cannot write {}: no image writer for this format (use .png)", name);
  const OIIO::ImageSpec spec(exemplarWidth, exemplarHeight, 1, OIIO::TypeDesc::UINT8);
  bool ok = out->open(temp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, pixels.data());
  const std::string error = out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    fail("cannot write {}: {}", name, error);
  }
  commitTempFile(temp, path);
}

FeatureMask loadFeatureMask(const std::filesystem::path& path, int expectedWidth, int expectedHeight) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) fail("feature mask {}: no such file", name);
  checkPngStructure(path);
  auto in = OIIO::ImageInput::open(name);
  if (!in) fail("feature mask {}: cannot read it: {}", name, OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  if (spec.nchannels < 1 || spec.width < 1 || spec.height < 1)
    fail("feature mask {}: empty image ({}×{}, {} channels)", name, spec.width, spec.height, spec.nchannels);
  if ((expectedWidth > 0 && spec.width != expectedWidth) || (expectedHeight > 0 && spec.height != expectedHeight))
    fail("feature mask {}: {}×{} pixels, but the exemplar is {}×{} texels", name, spec.width, spec.height,
         expectedWidth, expectedHeight);
  // Read as floats in [0, 1] (full scale of any integer format): no sRGB
  // decoding, the values are labels.
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  const bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
  const std::string error = in->geterror();
  in->close();
  if (!ok) fail("feature mask {}: cannot read it (truncated or damaged?): {}", name, error);
  std::vector<std::uint8_t> full(static_cast<std::size_t>(spec.width) * spec.height);
  for (std::size_t i = 0; i < full.size(); ++i) full[i] = pixels[i * spec.nchannels] >= 0.5f ? 1 : 0;
  return featureFromFullMask(full, spec.width, spec.height, path.stem().string());
}

}  // namespace btf::engine
