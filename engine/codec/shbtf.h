#pragma once
// The SH-BTF: a BTF compressed by double SH projection and uniform
// quantization (paper §3.1). Per texel and channel a k_l × k_v coefficient
// matrix C with f(l, v) = y(l)ᵀ C y(v); every coefficient layer (channel, j_l,
// j_v) is quantized to `bits` bits with its own scale and offset:
//   value = offset[layer] + scale[layer] · q,  q in 0..2^bits-1.
//
// File (.shbtf, little-endian):
//   "SHBTF001" | uint32 header bytes | JSON header | pad to 16 |
//   float scale[layers] | float offset[layers] | uint8 q[height][width][layers]
// with layer = (channel · k_l + j_l) · k_v + j_v. Written atomically.
#include "engine/codec/quantize.h"

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace btf::engine {

struct ShBtfShape {
  int width = 0;
  int height = 0;
  int lightBands = 0;
  int viewBands = 0;
  int bits = 8;
  int channels() const { return 3; }
  int lightCoefficients() const { return lightBands * lightBands; }
  int viewCoefficients() const { return viewBands * viewBands; }
  int layers() const { return channels() * lightCoefficients() * viewCoefficients(); }
  std::uint64_t texels() const { return static_cast<std::uint64_t>(width) * height; }
  // Throws btf::Error naming `what` when a field is out of range.
  void validate(const std::string& what) const;
};

class ShBtf {
public:
  ShBtf() = default;
  ShBtf(ShBtfShape shape, std::vector<float> scale, std::vector<float> offset, std::vector<std::uint8_t> data,
        nlohmann::json metadata);

  const ShBtfShape& shape() const { return shape_; }
  const std::vector<float>& scale() const { return quantization_.scale; }
  const std::vector<float>& offset() const { return quantization_.offset; }
  const std::vector<std::uint8_t>& data() const { return data_; }
  // Free-form provenance: source, fit, compression report.
  const nlohmann::json& metadata() const { return metadata_; }

  // Dequantized coefficients of texel (x, y): layers() floats in layer order.
  void texelCoefficients(int x, int y, float* out) const;
  // Reconstructed RGB radiance at texel (x, y) for unit light/view vectors in
  // the tile frame (z = normal). Directions below the horizon give 0.
  Eigen::Vector3f evaluate(int x, int y, const Eigen::Vector3d& light, const Eigen::Vector3d& view) const;
  // The same with the basis already evaluated (y(l): k_l values, y(v): k_v), for
  // callers that reconstruct many texels under one (light, view).
  Eigen::Vector3f evaluate(int x, int y, std::span<const double> yLight, std::span<const double> yView) const;

private:
  ShBtfShape shape_;
  LayerQuantization quantization_;
  std::vector<std::uint8_t> data_;
  nlohmann::json metadata_;
};

// y(l)ᵀ C y(v) for one channel's k_l × k_v block (row-major: j_l major), given
// the basis values; the one reconstruction formula every path shares.
float reconstructChannel(const float* coefficients, std::span<const double> yLight, std::span<const double> yView);

// Streaming writer: header and per-layer quantization first, then rows of
// quantized texels in order. commit() checks that every row was written.
class ShBtfWriter {
public:
  ShBtfWriter(const std::filesystem::path& path, const ShBtfShape& shape, std::span<const float> scale,
              std::span<const float> offset, const nlohmann::json& metadata);
  ~ShBtfWriter();
  ShBtfWriter(const ShBtfWriter&) = delete;
  ShBtfWriter& operator=(const ShBtfWriter&) = delete;
  // `rows` full rows of width·layers bytes.
  void writeRows(std::span<const std::uint8_t> quantized, int rows);
  void commit();

private:
  struct Impl;
  Impl* impl_;
};

void saveShBtf(const std::filesystem::path& path, const ShBtf& shbtf);
// Throws btf::Error naming the file: bad magic, truncated, inconsistent sizes,
// non-finite scales.
ShBtf loadShBtf(const std::filesystem::path& path);
// True when the file starts with the .shbtf magic.
bool isShBtfFile(const std::filesystem::path& path);

}  // namespace btf::engine
