#include "engine/image/image.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace btf::engine {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

void writeImage(const std::filesystem::path& path, const Image& image, const ImageWriteOptions& options) {
  const std::string ext = lowerExtension(path);
  const bool linear = ext == ".exr" || ext == ".hdr";
  if (!linear && ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    fail("{}: unknown image format '{}' (use .png, .jpg, .exr or .hdr)", path.string(), ext);
  if (image.width < 1 || image.height < 1) fail("{}: empty image", path.string());
  if (path.has_parent_path() && !std::filesystem::exists(path.parent_path()))
    fail("cannot write {}: folder {} does not exist", path.string(), path.parent_path().string());
  const std::filesystem::path temp = tempPathFor(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) fail("{}: no image writer for this format", path.string());
  bool ok = false;
  if (linear) {
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
    ok = out->open(temp.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, image.rgb.data());
  } else {
    std::vector<unsigned char> bytes(image.rgb.size());
    for (std::size_t i = 0; i < bytes.size(); ++i)
      bytes[i] = encodeSrgb8(image.rgb[i] * options.exposure);
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    ok = out->open(temp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  const std::string error = out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    fail("cannot write {}: {}", path.string(), error);
  }
  commitTempFile(temp, path);
}

Image readImage(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) fail("cannot read image {}: {}", path.string(), OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 1) fail("{}: image has no channels", path.string());
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
    fail("cannot read image {}: {}", path.string(), in->geterror());
  const bool encoded = spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::UINT16;
  Image image(spec.width, spec.height);
  for (int i = 0; i < spec.width * spec.height; ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = pixels[static_cast<std::size_t>(i) * spec.nchannels + std::min(c, spec.nchannels - 1)];
      image.rgb[static_cast<std::size_t>(i) * 3 + c] = encoded ? static_cast<float>(srgbToLinear(v)) : v;
    }
  return image;
}

Image concatenateHorizontally(const std::vector<Image>& images, int gap) {
  int width = 0, height = 0;
  for (const Image& im : images) {
    width += im.width + (width > 0 ? gap : 0);
    height = std::max(height, im.height);
  }
  Image out(width, height);
  int x0 = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) out.at(x0 + x, y) = im.at(x, y);
    x0 += im.width + gap;
  }
  return out;
}

}  // namespace btf::engine
