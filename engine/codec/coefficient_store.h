#pragma once
// Float SH coefficients of every texel between the fit pass and the
// quantization pass. Lives in memory when it fits the budget it is given,
// otherwise in an unlinked temporary file beside the output, so a BTF larger
// than RAM compresses with bounded memory.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace btf::engine {

class CoefficientStore {
public:
  // `floatsPerRow` floats per texel row; `height` rows. Spills to a file in
  // `spillFolder` when the total exceeds `memoryLimit` bytes.
  CoefficientStore(std::uint64_t floatsPerRow, int height, std::uint64_t memoryLimit,
                   const std::filesystem::path& spillFolder);
  ~CoefficientStore();
  CoefficientStore(const CoefficientStore&) = delete;
  CoefficientStore& operator=(const CoefficientStore&) = delete;

  void writeRows(int y0, int rows, std::span<const float> values);
  void readRows(int y0, int rows, std::span<float> values) const;
  bool inMemory() const { return fd_ < 0; }
  std::uint64_t bytes() const { return floatsPerRow_ * static_cast<std::uint64_t>(height_) * sizeof(float); }

private:
  std::uint64_t floatsPerRow_;
  int height_;
  std::vector<float> memory_;
  int fd_ = -1;
  std::filesystem::path spillPath_;
};

}  // namespace btf::engine
