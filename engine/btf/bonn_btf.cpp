// Reader of Bonn FMF/DFMF .btf files (conventions in bonn_btf.h).
#include "engine/btf/bonn_btf.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

namespace btf::engine {
namespace {

constexpr float kDrrEpsilon = 1e-5f;
constexpr std::uint32_t kMaxDirections = 100'000;
constexpr std::uint32_t kMaxSide = 65'536;

// Sequential little-endian reads with a bounds check naming the field.
class Reader {
public:
  explicit Reader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) fail("cannot open {}", path.string());
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }
  std::uint64_t pos() const { return pos_; }
  std::uint64_t size() const { return size_; }
  void bytes(void* dst, std::uint64_t n, const char* what) {
    if (n > size_ - pos_)
      fail("file {}: truncated while reading {} (needs {} bytes at offset {}, the file has {})", path_.string(), what, n,
           pos_, size_);
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (!in_) fail("cannot read {} at offset {}", path_.string(), pos_);
    pos_ += n;
  }
  template <typename T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof(T), what);
    return v;
  }
  int peek() { return pos_ < size_ ? in_.peek() : -1; }
  // Reads rows×cols scalars of `scalarSize` bytes (row-major) as a float
  // matrix transposed to cols × rows (so a file row is a column).
  Eigen::MatrixXf matrixTransposed(std::uint64_t rows, std::uint64_t cols, int scalarSize, const char* what) {
    if (rows * cols * static_cast<std::uint64_t>(scalarSize) > size_ - pos_)
      fail("file {}: truncated while reading {} ({}×{} values of {} bytes at offset {}, the file has {} bytes)",
           path_.string(), what, rows, cols, scalarSize, pos_, size_);
    Eigen::MatrixXf m(static_cast<Eigen::Index>(cols), static_cast<Eigen::Index>(rows));
    std::vector<std::uint8_t> row(cols * static_cast<std::uint64_t>(scalarSize));
    for (std::uint64_t r = 0; r < rows; ++r) {
      bytes(row.data(), row.size(), what);
      for (std::uint64_t c = 0; c < cols; ++c) {
        float v = 0;
        const std::uint8_t* p = row.data() + c * static_cast<std::uint64_t>(scalarSize);
        if (scalarSize == 2) {
          Eigen::half h;
          std::memcpy(&h, p, 2);
          v = static_cast<float>(h);
        } else if (scalarSize == 4) {
          std::memcpy(&v, p, 4);
        } else {
          double d;
          std::memcpy(&d, p, 8);
          v = static_cast<float>(d);
        }
        if (!std::isfinite(v))
          fail("file {}: {} has a NaN/Inf value at row {}, column {}", path_.string(), what, r, c);
        m(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(r)) = v;
      }
    }
    return m;
  }

private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::uint64_t size_ = 0, pos_ = 0;
};

Direction fromRadians(float theta, float phi) {
  return {theta * 180.0 / std::numbers::pi, phi * 180.0 / std::numbers::pi};
}

void checkScalarSize(int size, const std::filesystem::path& path) {
  if (size != 2 && size != 4 && size != 8)
    fail("file {}: scalar size {} is not 2 (half), 4 (float) or 8 (double)", path.string(), size);
}

}  // namespace

bool looksLikeBonnBtf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[10] = {};
  in.read(head, sizeof(head));
  const std::string s(head, static_cast<std::size_t>(in.gcount()));
  for (const char* sig : {"!FMF06FC", "!FMF12FCE", "!DFMF08FC"})
    if (s.rfind(sig, 0) == 0) return true;
  return false;
}

std::unique_ptr<BonnBtfSource> BonnBtfSource::open(const std::filesystem::path& path) {
  std::unique_ptr<BonnBtfSource> s(new BonnBtfSource);
  s->path_ = path;
  const std::string file = path.string();
  Reader r(path);

  // Signature: '!' + FourCC + fixed rest + optional 'R' (rotations stored).
  char head[5];
  r.bytes(head, 5, "the signature");
  const std::string four(head + 1, 4);
  std::string rest;
  if (head[0] != '!') fail("file {}: not a Bonn .btf (no '!' signature)", file);
  if (four == "FMF0") rest = "6FC";
  else if (four == "FMF1") rest = "2FCE";
  else if (four == "DFMF") rest = "08FC";
  else if (four == "PVF0" || four == "BDIF")
    fail("file {}: Bonn {} files are not supported (only FMF and DFMF)", file, four);
  else fail("file {}: unknown Bonn signature '!{}'", file, four);
  std::string got(rest.size(), '\0');
  r.bytes(got.data(), got.size(), "the signature");
  if (got != rest) fail("file {}: bad signature '!{}{}', expected '!{}{}'", file, four, got, four, rest);
  const bool rotations = r.peek() == 'R';
  if (rotations) r.get<char>("the signature");
  s->signature_ = "!" + four + rest + (rotations ? "R" : "");
  s->dfmf_ = four == "DFMF";

  // Common header; Size counts from the Size field through the channel names.
  const std::uint64_t start = r.pos();
  const auto headerSize = r.get<std::uint32_t>("the header size");
  s->version_ = r.get<std::uint32_t>("the header version");
  char text[3][80];
  r.bytes(text, sizeof(text), "the measurement strings");
  r.get<float>("PPMM");
  float rgbScale[3];
  r.bytes(rgbScale, sizeof(rgbScale), "the RGB scale");
  bool cosineIncluded = true;
  if (s->version_ > 1) cosineIncluded = r.get<std::uint32_t>("the cosine flag") != 0;
  if (s->version_ > 2) {
    const auto len = r.get<std::uint32_t>("the XML length");
    std::string xml(len, '\0');
    r.bytes(xml.data(), len, "the XML header");
  }
  if (s->version_ > 3) {
    const auto channels = r.get<std::uint32_t>("the channel count");
    if (channels != 3) fail("file {}: {} channels; only 3-channel (RGB) BTFs are supported", file, channels);
    for (std::uint32_t c = 0; c < channels; ++c) {
      const auto len = r.get<std::uint32_t>("a channel name length");
      std::string name(len, '\0');
      r.bytes(name.data(), len, "a channel name");
    }
  }
  if (r.pos() - start != headerSize)
    fail("file {}: inconsistent header: the size field says {} bytes, the fields take {}", file, headerSize,
         r.pos() - start);

  // Bidirectional sampling: every view must list the same lights.
  const auto nv = r.get<std::uint32_t>("the view count");
  if (nv == 0 || nv > kMaxDirections) fail("file {}: implausible view count {}", file, nv);
  std::vector<Direction> views, lights;
  std::vector<float> firstLights;
  for (std::uint32_t v = 0; v < nv; ++v) {
    const auto vt = r.get<float>("a view angle"), vp = r.get<float>("a view angle");
    if (!std::isfinite(vt) || !std::isfinite(vp)) fail("file {}: view {} has a NaN/Inf angle", file, v);
    views.push_back(fromRadians(vt, vp));
    const auto nl = r.get<std::uint32_t>("a light count");
    if (nl == 0 || nl > kMaxDirections) fail("file {}: view {} has an implausible light count {}", file, v, nl);
    if (v > 0 && nl != firstLights.size() / 2)
      fail("file {}: view ({:.1f}°, {:.1f}°) has {} lights, expected {}", file, views.back().thetaDeg,
           views.back().phiDeg, nl, firstLights.size() / 2);
    std::vector<float> angles(2 * static_cast<std::size_t>(nl));
    r.bytes(angles.data(), angles.size() * sizeof(float), "a light list");
    if (v == 0) {
      firstLights = angles;
      for (std::uint32_t l = 0; l < nl; ++l) {
        if (!std::isfinite(angles[2 * l]) || !std::isfinite(angles[2 * l + 1]))
          fail("file {}: light {} has a NaN/Inf angle", file, l);
        lights.push_back(fromRadians(angles[2 * l], angles[2 * l + 1]));
      }
    } else {
      for (std::size_t k = 0; k < angles.size(); ++k)
        if (!(std::abs(angles[k] - firstLights[k]) <= 1e-4f))
          fail("file {}: view ({:.1f}°, {:.1f}°) has a different light set than the first view (light {})", file,
               views.back().thetaDeg, views.back().phiDeg, k / 2);
    }
  }
  s->views_ = DirectionSet("bonn", std::move(views));
  s->lights_ = DirectionSet("bonn", std::move(lights));
  for (DirectionSet* set : {&s->views_, &s->lights_}) {
    const DirectionSet ubo2014 = DirectionSet::ubo2014();
    bool all = set->size() == ubo2014.size();
    for (std::size_t i = 0; all && i < set->size(); ++i) all = ubo2014.find((*set)[i], 0.05) >= 0;
    if (all) *set = DirectionSet("ubo2014", set->directions());
  }
  const auto width = r.get<std::uint32_t>("the width"), height = r.get<std::uint32_t>("the height");
  if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide)
    fail("file {}: implausible size {}×{}", file, width, height);
  s->width_ = static_cast<int>(width);
  s->height_ = static_cast<int>(height);
  if (rotations) {
    const auto n = r.get<std::uint32_t>("the rotation count");
    if (static_cast<std::uint64_t>(n) * 36 > r.size() - r.pos())
      fail("file {}: truncated while reading {} rotations", file, n);
    std::vector<float> rot(9 * static_cast<std::size_t>(n));
    r.bytes(rot.data(), rot.size() * sizeof(float), "the rotations");
    s->rotations_ = n;
  }
  const std::uint64_t nl = s->lights_.size(), texels = std::uint64_t{width} * height;

  if (!s->dfmf_) {
    if (four == "FMF1") {
      const auto headerVersion = r.get<std::uint8_t>("the FMF header version");
      if (headerVersion >= 3) fail("file {}: FMF header version {} is not supported (at most 2)", file, headerVersion);
      if (headerVersion >= 1) s->dynamicRangeReduction_ = r.get<std::uint32_t>("the dynamic-range flag") != 0;
      if (headerVersion >= 2) {
        const auto hw = r.get<std::uint32_t>("the height-map width"), hh = r.get<std::uint32_t>("the height-map height");
        const std::uint64_t bytes = std::uint64_t{hw} * hh * 2;
        if (bytes > r.size() - r.pos()) fail("file {}: truncated while reading the {}×{} height map", file, hw, hh);
        std::vector<std::uint8_t> skip(bytes);
        r.bytes(skip.data(), bytes, "the height map");
      }
    }
    const auto k0 = r.get<std::uint32_t>("the component count");
    const int scalar = r.get<std::uint8_t>("the scalar size");
    const auto k1 = r.get<std::uint32_t>("the component count");
    const auto rows = r.get<std::uint32_t>("the row count"), cols = r.get<std::uint32_t>("the column count");
    checkScalarSize(scalar, path);
    s->scalarSize_ = scalar;
    const std::uint32_t k = std::min(k0, k1);
    if (k == 0) fail("file {}: the SVD has no components", file);
    if (rows != nl * nv * 3)
      fail("file {}: inconsistent counts: U has {} rows, expected lights × views × channels = {}×{}×3 = {}", file, rows,
           nl, nv, nl * nv * 3);
    if (cols != texels)
      fail("file {}: inconsistent counts: SxV has {} rows, expected width × height = {}", file, cols, texels);
    r.matrixTransposed(1, k, scalar, "the singular values");
    const Eigen::MatrixXf u = r.matrixTransposed(rows, k, scalar, "U").transpose();  // rows × k
    Factors f;
    // File row (view·L + light)·3 + c  ->  our row c·V·L + view·L + light.
    f.u.resize(u.rows(), u.cols());
    const std::uint64_t vl = nl * nv;
    for (std::uint64_t lv = 0; lv < vl; ++lv)
      for (std::uint64_t c = 0; c < 3; ++c)
        f.u.row(static_cast<Eigen::Index>(c * vl + lv)) = u.row(static_cast<Eigen::Index>(lv * 3 + c));
    f.sxv = r.matrixTransposed(cols, k, scalar, "SxV");
    s->factors_.push_back(std::move(f));
  } else {
    r.get<std::uint32_t>("the component count");
    s->colorModel_ = r.get<std::int32_t>("the colour model");
    if (s->colorModel_ != 0 && s->colorModel_ != 11)
      fail("file {}: DFMF colour model {} is not supported (0 = RGB and 11 = Ylog-U/Y-V/Y are)", file, s->colorModel_);
    float meanAndTransform[12];
    r.bytes(meanAndTransform, sizeof(meanAndTransform), "the colour mean and transform");
    for (int c = 0; c < 3; ++c) {
      const int scalar = r.get<std::uint8_t>("a channel's scalar size");
      checkScalarSize(scalar, path);
      s->scalarSize_ = scalar;
      const auto k = r.get<std::uint32_t>("a channel's component count");
      const auto rows = r.get<std::uint32_t>("a channel's row count"), cols = r.get<std::uint32_t>("a channel's column count");
      if (k == 0) fail("file {}: channel {} has no SVD components", file, c);
      if (rows != nl * nv)
        fail("file {}: inconsistent counts: channel {} U has {} rows, expected lights × views = {}", file, c, rows, nl * nv);
      if (cols != texels)
        fail("file {}: inconsistent counts: channel {} SxV has {} rows, expected width × height = {}", file, c, cols, texels);
      r.matrixTransposed(1, k, scalar, "the singular values");
      Factors f;
      f.u = r.matrixTransposed(rows, k, scalar, "U").transpose();  // file row view·L + light is already our order
      f.sxv = r.matrixTransposed(cols, k, scalar, "SxV");
      s->factors_.push_back(std::move(f));
    }
  }
  if (r.pos() != r.size()) fail("file {}: {} trailing bytes after the SVD data", file, r.size() - r.pos());

  s->multiplyCosine_ = !cosineIncluded;
  for (const auto& d : s->lights_.directions()) s->cosLight_.push_back(static_cast<float>(std::max(0.0, d.vector().z())));
  return s;
}

void BonnBtfSource::readRows(int y0, int y1, float* out) const {
  BTF_CHECK(0 <= y0 && y0 <= y1 && y1 <= height_);
  const Eigen::Index first = static_cast<Eigen::Index>(y0) * width_;
  const Eigen::Index texels = static_cast<Eigen::Index>(y1 - y0) * width_;
  const Eigen::Index nl = static_cast<Eigen::Index>(lights_.size());
  const Eigen::Index vl = nl * static_cast<Eigen::Index>(views_.size());
  // out is column-major (3·V·L) × texels: one column per texel.
  Eigen::Map<Eigen::MatrixXf> result(out, 3 * vl, texels);
  if (!dfmf_) {
    result.noalias() = factors_[0].u * factors_[0].sxv.middleCols(first, texels);
    if (dynamicRangeReduction_) result = (result.array().exp() - kDrrEpsilon).matrix();
  } else {
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index t = 0; t < texels; t += 256) {
        const Eigen::Index n = std::min<Eigen::Index>(256, texels - t);
        Eigen::MatrixXf p = factors_[c].u * factors_[c].sxv.middleCols(first + t, n);
        for (Eigen::Index j = 0; j < n; ++j) result.col(t + j).segment(c * vl, vl) = p.col(j);
      }
    if (colorModel_ == 11) {
      for (Eigen::Index t = 0; t < texels; ++t) {
        auto col = result.col(t);
        for (Eigen::Index i = 0; i < vl; ++i) {
          const float y = std::exp(col(i)) - kDrrEpsilon;
          const float u = col(vl + i) * y + kDrrEpsilon, v = col(2 * vl + i) * y + kDrrEpsilon;
          col(i) = y + 1.13983f * v;
          col(vl + i) = y - 0.39465f * u - 0.5806f * v;
          col(2 * vl + i) = y + 2.03211f * u;
        }
      }
    }
  }
  if (multiplyCosine_)
    for (Eigen::Index t = 0; t < texels; ++t)
      for (Eigen::Index i = 0; i < 3 * vl; ++i) result(i, t) *= cosLight_[static_cast<std::size_t>(i % nl)];
  for (Eigen::Index t = 0; t < texels; ++t)
    if (!result.col(t).allFinite())
      fail("file {}: texel ({}, {}) decodes to NaN/Inf", path_.string(), (first + t) % width_, (first + t) / width_);
}

std::string BonnBtfSource::description() const {
  return fmt::format("Bonn {} {} ({}, {}×{}, {}×{})", dfmf_ ? "DFMF" : "FMF", path_.filename().string(),
                     scalarSize_ == 2 ? "half" : scalarSize_ == 4 ? "float" : "double", width_, height_, lights_.size(),
                     views_.size());
}

nlohmann::json BonnBtfSource::info() const {
  nlohmann::json j = {{"kind", dfmf_ ? "bonn_dfmf" : "bonn_fmf"}, {"path", path_.string()}, {"signature", signature_},
                      {"version", version_}, {"width", width_}, {"height", height_}, {"lights", lights_.size()},
                      {"views", views_.size()}, {"light_set", lights_.name()}, {"view_set", views_.name()},
                      {"scalar_size", scalarSize_}, {"rotations", rotations_},
                      {"cosine_multiplied_on_read", multiplyCosine_}};
  std::vector<int> ranks;
  for (const auto& f : factors_) ranks.push_back(static_cast<int>(f.u.cols()));
  j["components"] = ranks;
  if (dfmf_) j["color_model"] = colorModel_;
  else j["dynamic_range_reduction"] = dynamicRangeReduction_;
  return j;
}

}  // namespace btf::engine
