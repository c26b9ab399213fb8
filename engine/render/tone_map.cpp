// Exposure, tone-map operators and the output files of a render (tone_map.h).
#include "engine/render/tone_map.h"

#include "engine/util/error.h"
#include "engine/util/srgb.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace btf::engine {

float toneMapValue(float x, ToneMap op, float exposureScale) {
  x *= exposureScale;
  if (!(x > 0)) return 0.0f;  // also NaN
  switch (op) {
    case ToneMap::Reinhard: return x / (1.0f + x);
    case ToneMap::Aces: return std::clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
    case ToneMap::Clamp: return std::min(x, 1.0f);
  }
  return 0.0f;
}

Image toneMapImage(const Image& radiance, ToneMap op, double exposureStops) {
  const auto scale = static_cast<float>(std::exp2(exposureStops));
  Image out(radiance.width, radiance.height);
  for (std::size_t i = 0; i < radiance.rgb.size(); ++i) out.rgb[i] = toneMapValue(radiance.rgb[i], op, scale);
  return out;
}

std::vector<std::uint8_t> toneMapSrgb8(const Image& radiance, ToneMap op, double exposureStops) {
  const auto scale = static_cast<float>(std::exp2(exposureStops));
  std::vector<std::uint8_t> out(radiance.rgb.size());
  for (std::size_t i = 0; i < radiance.rgb.size(); ++i) out[i] = encodeSrgb8(toneMapValue(radiance.rgb[i], op, scale));
  return out;
}

namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

void checkRenderOutput(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".exr" && ext != ".png")
    fail("{}: unsupported output format '{}' (use .png or .exr)", path.string(), ext);
}

void writeRender(const std::filesystem::path& path, const Image& radiance, const SceneOutput& output) {
  checkRenderOutput(path);
  if (lowerExtension(path) == ".exr") {
    writeImage(path, radiance);
  } else {
    // writeImage encodes 8-bit outputs with the same exact sRGB curve (srgb.h).
    writeImage(path, toneMapImage(radiance, output.toneMap, output.exposure));
  }
}

}  // namespace btf::engine
