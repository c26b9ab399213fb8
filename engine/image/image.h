#pragma once
// Linear RGB float images and their files. PNG/JPEG outputs are tone-mapped
// (exposure, clamp, sRGB encoding); EXR/HDR outputs stay linear. Every write
// is atomic (temp file + rename).
#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace btf::engine {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // linear, row-major from the top row, 3 floats per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0.0f) {}
  Eigen::Map<Eigen::Vector3f> at(int x, int y) {
    return Eigen::Map<Eigen::Vector3f>(rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3);
  }
  Eigen::Map<const Eigen::Vector3f> at(int x, int y) const {
    return Eigen::Map<const Eigen::Vector3f>(rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3);
  }
};

struct ImageWriteOptions {
  float exposure = 1.0f;  // linear multiplier before tone mapping (8-bit formats only)
};

// Format from the extension: .png/.jpg/.jpeg (8-bit sRGB) or .exr/.hdr (linear float).
void writeImage(const std::filesystem::path& path, const Image& image, const ImageWriteOptions& options = {});
// Reads any OpenImageIO format as linear RGB (8-bit sRGB decoded). Throws
// btf::Error naming the file.
Image readImage(const std::filesystem::path& path);

// Side by side, left to right, with `gap` black pixels between.
Image concatenateHorizontally(const std::vector<Image>& images, int gap = 2);

}  // namespace btf::engine
