#pragma once
// Shared helpers of the btf tests: a scratch folder and a BtfSource with a
// known analytic pattern.
#include "engine/btf/btf_source.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace btf::engine::testing {

// A fresh folder under the system temp dir, removed at the end of the test.
class ScratchDir {
public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("btftile_btf_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

// value(x, y, c, view, light) in [0.02, 0.98]: smooth, different per index.
inline float patternValue(int x, int y, int c, std::size_t v, std::size_t l) {
  const double t = 0.37 * x + 0.61 * y + 1.3 * c + 0.23 * static_cast<double>(v) + 0.71 * static_cast<double>(l);
  return static_cast<float>(0.5 + 0.48 * std::sin(t));
}

class PatternSource final : public BtfSource {
public:
  PatternSource(int w, int h, DirectionSet lights, DirectionSet views)
      : w_(w), h_(h), lights_(std::move(lights)), views_(std::move(views)) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  const DirectionSet& lights() const override { return lights_; }
  const DirectionSet& views() const override { return views_; }
  void readRows(int y0, int y1, float* out) const override {
    const std::size_t nl = lights_.size(), nv = views_.size();
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w_; ++x)
        for (int c = 0; c < 3; ++c)
          for (std::size_t v = 0; v < nv; ++v)
            for (std::size_t l = 0; l < nl; ++l)
              out[((((static_cast<std::size_t>(y - y0) * w_ + x) * 3 + c) * nv + v) * nl) + l] = patternValue(x, y, c, v, l);
  }
  std::string description() const override { return "pattern"; }
  nlohmann::json info() const override { return {{"kind", "pattern"}}; }

private:
  int w_, h_;
  DirectionSet lights_, views_;
};

// A few directions including an off-ring one (tests must not assume a set).
inline DirectionSet smallSet() {
  return DirectionSet("small", {{0, 0}, {30, 0}, {30, 120}, {45, 270}, {60, 45}, {75, 300}, {52.5, 7.5}});
}

inline std::vector<float> readAll(const BtfSource& s) {
  std::vector<float> v(s.floatsPerRow() * static_cast<std::size_t>(s.height()));
  s.readRows(0, s.height(), v.data());
  return v;
}

inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace btf::engine::testing
