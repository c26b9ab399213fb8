#include "engine/codec/shbtf.h"

#include "engine/sh/basis.h"
#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

namespace btf::engine {
namespace {

constexpr std::array<char, 8> kMagic = {'S', 'H', 'B', 'T', 'F', '0', '0', '1'};
constexpr std::size_t kAlign = 16;

std::string headerBytes(const ShBtfShape& shape, const nlohmann::json& metadata) {
  nlohmann::json header = {
      {"width", shape.width},         {"height", shape.height}, {"channels", shape.channels()},
      {"light_bands", shape.lightBands}, {"view_bands", shape.viewBands}, {"bits", shape.bits},
      {"layer_order", "channel, light coefficient, view coefficient"},
      {"sh_convention", "real orthonormal, no Condon-Shortley phase, index l(l+1)+m"},
      {"metadata", metadata}};
  std::string text = header.dump();
  const std::size_t total = kMagic.size() + 4 + text.size();
  text.append((kAlign - total % kAlign) % kAlign, ' ');
  return text;
}

}  // namespace

void ShBtfShape::validate(const std::string& what) const {
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    fail("{}: texel size {}×{} is out of range", what, width, height);
  if (lightBands < 1 || lightBands > kMaxShBands || viewBands < 1 || viewBands > kMaxShBands)
    fail("{}: SH bands {}×{} out of range 1..{}", what, lightBands, viewBands, kMaxShBands);
  if (bits < 1 || bits > 8) fail("{}: {} quantization bits, expected 1..8", what, bits);
}

ShBtf::ShBtf(ShBtfShape shape, std::vector<float> scale, std::vector<float> offset, std::vector<std::uint8_t> data,
             nlohmann::json metadata)
    : shape_(shape), quantization_{shape.bits, std::move(scale), std::move(offset)}, data_(std::move(data)),
      metadata_(std::move(metadata)) {
  BTF_CHECK(quantization_.scale.size() == static_cast<std::size_t>(shape_.layers()));
  BTF_CHECK(quantization_.offset.size() == quantization_.scale.size());
  BTF_CHECK(data_.size() == shape_.texels() * static_cast<std::uint64_t>(shape_.layers()));
}

void ShBtf::texelCoefficients(int x, int y, float* out) const {
  BTF_DCHECK(x >= 0 && y >= 0 && x < shape_.width && y < shape_.height);
  const auto layers = static_cast<std::size_t>(shape_.layers());
  const std::uint8_t* q = data_.data() + (static_cast<std::size_t>(y) * shape_.width + x) * layers;
  quantization_.dequantize({q, layers}, {out, layers});
}

float reconstructChannel(const float* coefficients, std::span<const double> yLight, std::span<const double> yView) {
  double sum = 0;
  const std::size_t kv = yView.size();
  for (std::size_t jl = 0; jl < yLight.size(); ++jl) {
    double row = 0;
    for (std::size_t jv = 0; jv < kv; ++jv) row += coefficients[jl * kv + jv] * yView[jv];
    sum += yLight[jl] * row;
  }
  return static_cast<float>(sum);
}

Eigen::Vector3f ShBtf::evaluate(int x, int y, const Eigen::Vector3d& light, const Eigen::Vector3d& view) const {
  if (light.z() <= 0 || view.z() <= 0) return Eigen::Vector3f::Zero();
  const Eigen::VectorXd yl = evalSh(shape_.lightBands, light);
  const Eigen::VectorXd yv = evalSh(shape_.viewBands, view);
  return evaluate(x, y, std::span<const double>(yl.data(), static_cast<std::size_t>(yl.size())),
                  std::span<const double>(yv.data(), static_cast<std::size_t>(yv.size())));
}

Eigen::Vector3f ShBtf::evaluate(int x, int y, std::span<const double> yLight, std::span<const double> yView) const {
  BTF_DCHECK(yLight.size() == static_cast<std::size_t>(shape_.lightCoefficients()));
  BTF_DCHECK(yView.size() == static_cast<std::size_t>(shape_.viewCoefficients()));
  std::vector<float> c(static_cast<std::size_t>(shape_.layers()));
  texelCoefficients(x, y, c.data());
  const std::size_t block = static_cast<std::size_t>(shape_.lightCoefficients() * shape_.viewCoefficients());
  Eigen::Vector3f rgb;
  for (int ch = 0; ch < 3; ++ch) rgb[ch] = reconstructChannel(c.data() + static_cast<std::size_t>(ch) * block, yLight, yView);
  return rgb;
}

struct ShBtfWriter::Impl {
  AtomicFile file;
  ShBtfShape shape;
  int rowsWritten = 0;
  explicit Impl(const std::filesystem::path& path) : file(path) {}
};

ShBtfWriter::ShBtfWriter(const std::filesystem::path& path, const ShBtfShape& shape, std::span<const float> scale,
                         std::span<const float> offset, const nlohmann::json& metadata)
    : impl_(new Impl(path)) {
  shape.validate(path.string());
  BTF_CHECK(scale.size() == static_cast<std::size_t>(shape.layers()) && offset.size() == scale.size());
  impl_->shape = shape;
  const std::string header = headerBytes(shape, metadata);
  const auto length = static_cast<std::uint32_t>(header.size());
  impl_->file.write(kMagic.data(), kMagic.size());
  impl_->file.write(&length, sizeof length);
  impl_->file.writeString(header);
  impl_->file.write(scale);
  impl_->file.write(offset);
}

ShBtfWriter::~ShBtfWriter() { delete impl_; }

void ShBtfWriter::writeRows(std::span<const std::uint8_t> quantized, int rows) {
  BTF_CHECK(quantized.size() == static_cast<std::size_t>(rows) * impl_->shape.width * impl_->shape.layers());
  BTF_CHECK(impl_->rowsWritten + rows <= impl_->shape.height);
  impl_->file.write(quantized);
  impl_->rowsWritten += rows;
}

void ShBtfWriter::commit() {
  BTF_CHECK(impl_->rowsWritten == impl_->shape.height);
  impl_->file.commit();
}

void saveShBtf(const std::filesystem::path& path, const ShBtf& shbtf) {
  ShBtfWriter writer(path, shbtf.shape(), shbtf.scale(), shbtf.offset(), shbtf.metadata());
  writer.writeRows(shbtf.data(), shbtf.shape().height);
  writer.commit();
}

bool isShBtfFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  return in.read(magic.data(), magic.size()) && magic == kMagic;
}

ShBtf loadShBtf(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open {}", name);
  std::array<char, 8> magic{};
  std::uint32_t length = 0;
  if (!in.read(magic.data(), magic.size()) || magic != kMagic) fail("{}: not an SH-BTF file (bad magic)", name);
  if (!in.read(reinterpret_cast<char*>(&length), sizeof length) || length > (1u << 26))
    fail("{}: truncated or corrupt header", name);
  std::string text(length, '\0');
  if (!in.read(text.data(), length)) fail("{}: truncated header", name);
  nlohmann::json header;
  ShBtfShape shape;
  try {
    header = nlohmann::json::parse(text);
    shape.width = header.at("width").get<int>();
    shape.height = header.at("height").get<int>();
    shape.lightBands = header.at("light_bands").get<int>();
    shape.viewBands = header.at("view_bands").get<int>();
    shape.bits = header.at("bits").get<int>();
  } catch (const nlohmann::json::exception& e) {
    fail("{}: bad header: {}", name, e.what());
  }
  shape.validate(name);
  const auto layers = static_cast<std::size_t>(shape.layers());
  std::vector<float> scale(layers), offset(layers);
  std::vector<std::uint8_t> data(shape.texels() * layers);
  const std::uint64_t expected = kMagic.size() + 4 + length + 2 * layers * sizeof(float) + data.size();
  const std::uint64_t actual = std::filesystem::file_size(path);
  if (actual < expected) fail("{}: truncated: {} bytes, expected {}", name, actual, expected);
  if (actual > expected) fail("{}: {} trailing bytes after the data", name, actual - expected);
  in.read(reinterpret_cast<char*>(scale.data()), static_cast<std::streamsize>(layers * sizeof(float)));
  in.read(reinterpret_cast<char*>(offset.data()), static_cast<std::streamsize>(layers * sizeof(float)));
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!in) fail("{}: truncated data", name);
  for (std::size_t i = 0; i < layers; ++i)
    if (!std::isfinite(scale[i]) || !std::isfinite(offset[i]) || scale[i] < 0)
      fail("{}: layer {} has a bad quantization scale/offset ({}, {})", name, i, scale[i], offset[i]);
  nlohmann::json metadata = header.value("metadata", nlohmann::json::object());
  return ShBtf(shape, std::move(scale), std::move(offset), std::move(data), std::move(metadata));
}

}  // namespace btf::engine
