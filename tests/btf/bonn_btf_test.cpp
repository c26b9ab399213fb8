// Bonn FMF/DFMF files are written here by a tiny writer that follows the
// layout of notes/btf_formats.md, then decoded by BonnBtfSource.
#include "engine/btf/bonn_btf.h"
#include "engine/util/error.h"
#include "test_helpers.h"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

namespace btf::engine {
namespace {

using testing::ScratchDir;

class Bytes {
public:
  template <typename T>
  void put(T v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    data.append(p, sizeof(T));
  }
  void text(const std::string& s) { data += s; }
  // Row-major matrix of scalars of `size` bytes.
  void matrix(const Eigen::MatrixXd& m, int size) {
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) {
        if (size == 2) put(Eigen::half(static_cast<float>(m(r, c))));
        else if (size == 4) put(static_cast<float>(m(r, c)));
        else put(m(r, c));
      }
  }
  std::string data;
};

struct TinyBtf {
  int w = 3, h = 2, k = 2;
  std::vector<Direction> lights{{0, 0}, {30, 90}, {60, 200}};
  std::vector<Direction> views{{0, 0}, {45, 45}};
  std::uint32_t version = 4;
  bool cosineIncluded = true;
};

void commonHeader(Bytes& b, const TinyBtf& t, bool rotations) {
  Bytes meta;
  meta.put(t.version);
  meta.text(std::string(240, '\0'));  // three 80-char strings
  meta.put(1.0f);                     // PPMM
  meta.put(1.0f), meta.put(1.0f), meta.put(1.0f);
  if (t.version > 1) meta.put(static_cast<std::uint32_t>(t.cosineIncluded));
  if (t.version > 2) meta.put(std::uint32_t{5}), meta.text("<x/>!");
  if (t.version > 3) {
    meta.put(std::uint32_t{3});
    for (const char* n : {"R", "G", "B"}) meta.put(std::uint32_t{1}), meta.text(n);
  }
  b.put(static_cast<std::uint32_t>(meta.data.size() + 4));
  b.data += meta.data;
  auto rad = [](double deg) { return static_cast<float>(deg * std::numbers::pi / 180); };
  b.put(static_cast<std::uint32_t>(t.views.size()));
  for (const auto& v : t.views) {
    b.put(rad(v.thetaDeg)), b.put(rad(v.phiDeg));
    b.put(static_cast<std::uint32_t>(t.lights.size()));
    for (const auto& l : t.lights) b.put(rad(l.thetaDeg)), b.put(rad(l.phiDeg));
  }
  b.put(static_cast<std::uint32_t>(t.w)), b.put(static_cast<std::uint32_t>(t.h));
  if (rotations) {
    b.put(std::uint32_t{1});
    for (int i = 0; i < 9; ++i) b.put(i % 4 == 0 ? 1.0f : 0.0f);
  }
}

// Values on a 1/16 grid are exact in half precision.
Eigen::MatrixXd gridRandom(Eigen::Index rows, Eigen::Index cols, unsigned seed, double lo, double hi) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m(i) = std::round((lo + (hi - lo) * static_cast<double>(rng() % 10000) / 10000.0) * 16) / 16;
  return m;
}

std::size_t index(const TinyBtf& t, int texel, int c, std::size_t v, std::size_t l) {
  return ((static_cast<std::size_t>(texel) * 3 + static_cast<std::size_t>(c)) * t.views.size() + v) * t.lights.size() + l;
}

void expectClose(float a, double b) { EXPECT_NEAR(a, b, 1e-5 * std::max(1.0, std::abs(b))); }

TEST(BonnBtf, FmfFloatAndHalfDecode) {
  ScratchDir dir("bonn_fmf");
  for (const int scalar : {4, 2, 8}) {
    for (const bool fmf1 : {false, true}) {
      TinyBtf t;
      t.version = fmf1 ? 4 : 2;
      const std::size_t nl = t.lights.size(), nv = t.views.size();
      const Eigen::Index rows = static_cast<Eigen::Index>(nl * nv * 3), cols = t.w * t.h;
      const Eigen::MatrixXd u = gridRandom(rows, t.k, 1, -0.5, 1.0), sxv = gridRandom(cols, t.k, 2, 0.0, 0.5);
      Bytes b;
      b.text(fmf1 ? "!FMF12FCE" : "!FMF06FC");
      if (fmf1) b.text("R");
      commonHeader(b, t, fmf1);
      if (fmf1) b.put(std::uint8_t{1}), b.put(std::uint32_t{1});  // header version 1, dynamic-range reduction on
      b.put(static_cast<std::uint32_t>(t.k)), b.put(static_cast<std::uint8_t>(scalar)), b.put(static_cast<std::uint32_t>(t.k));
      b.put(static_cast<std::uint32_t>(rows)), b.put(static_cast<std::uint32_t>(cols));
      b.matrix(Eigen::MatrixXd::Ones(1, t.k), scalar);
      b.matrix(u, scalar);
      b.matrix(sxv, scalar);
      const auto path = dir / fmt::format("fmf{}_{}.btf", fmf1, scalar);
      testing::writeBytes(path, b.data);

      const auto s = openBtf(path, 0);
      ASSERT_EQ(s->width(), t.w);
      ASSERT_EQ(s->height(), t.h);
      ASSERT_EQ(s->lights().size(), nl);
      EXPECT_NEAR(s->lights()[2].thetaDeg, 60, 1e-4);
      EXPECT_NEAR(s->views()[1].phiDeg, 45, 1e-4);
      const auto got = testing::readAll(*s);
      for (int y = 0; y < t.h; ++y)
        for (int x = 0; x < t.w; ++x)
          for (int c = 0; c < 3; ++c)
            for (std::size_t v = 0; v < nv; ++v)
              for (std::size_t l = 0; l < nl; ++l) {
                // btf.hh: U row (view·L + light)·C + c, SxV row y·W + x.
                double value = u.row(static_cast<Eigen::Index>((v * nl + l) * 3 + static_cast<std::size_t>(c)))
                                   .dot(sxv.row(y * t.w + x));
                if (fmf1) value = std::exp(value) - 1e-5;
                expectClose(got[index(t, y * t.w + x, c, v, l)], value);
              }

      // Truncated and trailing files fail and name the file.
      for (const std::string& bad : {b.data.substr(0, b.data.size() - 3), b.data + "zz", b.data.substr(0, 40)}) {
        const auto badPath = dir / "broken.btf";
        testing::writeBytes(badPath, bad);
        try {
          BonnBtfSource::open(badPath);
          FAIL() << "accepted a broken file";
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("broken.btf"), std::string::npos) << e.what();
        }
      }
    }
  }
}

TEST(BonnBtf, DfmfRgbAndYuvDecode) {
  ScratchDir dir("bonn_dfmf");
  for (const int model : {0, 11}) {
    for (const int scalar : {4, 2}) {
      TinyBtf t;
      t.version = 3;
      t.cosineIncluded = model == 11;  // model 0 file: cos θ_l not included -> multiplied on read
      const std::size_t nl = t.lights.size(), nv = t.views.size();
      const Eigen::Index rows = static_cast<Eigen::Index>(nl * nv), cols = t.w * t.h;
      Bytes b;
      b.text("!DFMF08FCR");
      commonHeader(b, t, true);
      b.put(static_cast<std::uint32_t>(t.k)), b.put(static_cast<std::int32_t>(model));
      for (int i = 0; i < 12; ++i) b.put(0.0f);  // mean, transform (unused by models 0 and 11)
      std::vector<Eigen::MatrixXd> us, sxvs;
      for (int c = 0; c < 3; ++c) {
        const int k = t.k + c;  // channels may have different ranks
        us.push_back(gridRandom(rows, k, 10 + static_cast<unsigned>(c), -0.25, 0.75));
        sxvs.push_back(gridRandom(cols, k, 20 + static_cast<unsigned>(c), 0.0, 0.5));
        b.put(static_cast<std::uint8_t>(scalar)), b.put(static_cast<std::uint32_t>(k));
        b.put(static_cast<std::uint32_t>(rows)), b.put(static_cast<std::uint32_t>(cols));
        b.matrix(Eigen::MatrixXd::Ones(1, k), scalar);
        b.matrix(us.back(), scalar);
        b.matrix(sxvs.back(), scalar);
      }
      const auto path = dir / fmt::format("dfmf{}_{}.btf", model, scalar);
      testing::writeBytes(path, b.data);
      const auto s = openBtf(path, 0);
      const auto got = testing::readAll(*s);
      for (int texel = 0; texel < t.w * t.h; ++texel)
        for (std::size_t v = 0; v < nv; ++v)
          for (std::size_t l = 0; l < nl; ++l) {
            double ch[3];
            for (int c = 0; c < 3; ++c) ch[c] = us[static_cast<std::size_t>(c)].row(static_cast<Eigen::Index>(v * nl + l)).dot(sxvs[static_cast<std::size_t>(c)].row(texel));
            double rgb[3] = {ch[0], ch[1], ch[2]};
            if (model == 11) {
              const double y = std::exp(ch[0]) - 1e-5, uu = ch[1] * y + 1e-5, vv = ch[2] * y + 1e-5;
              rgb[0] = y + 1.13983 * vv;
              rgb[1] = y - 0.39465 * uu - 0.5806 * vv;
              rgb[2] = y + 2.03211 * uu;
            } else {
              for (double& x : rgb) x *= std::cos(t.lights[l].thetaDeg * std::numbers::pi / 180);
            }
            for (int c = 0; c < 3; ++c) expectClose(got[index(t, texel, c, v, l)], rgb[c]);
          }
      const auto badPath = dir / "cut.btf";
      testing::writeBytes(badPath, b.data.substr(0, b.data.size() - 1));
      try {
        openBtf(badPath, 0);
        FAIL();
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cut.btf"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(BonnBtf, InconsistentHeadersAreRejected) {
  ScratchDir dir("bonn_bad");
  TinyBtf t;
  Bytes b;
  b.text("!DFMF08FCR");
  commonHeader(b, t, true);
  // Change the second view's light count from 3 to 2.
  std::string bytes = b.data;
  const std::size_t viewBlock = 8 + 4 + 8 * t.lights.size();
  const std::size_t secondCount = bytes.size() - 8 - (4 + 36) - viewBlock + 8;
  const std::uint32_t two = 2;
  std::memcpy(bytes.data() + secondCount, &two, 4);
  testing::writeBytes(dir / "lights.btf", bytes);
  try {
    BonnBtfSource::open(dir / "lights.btf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has 2 lights, expected 3"), std::string::npos) << e.what();
  }
  testing::writeBytes(dir / "pvf.btf", "!PVF06FC" + std::string(100, '\0'));
  EXPECT_THROW(openBtf(dir / "pvf.btf", 0), Error);
}

}  // namespace
}  // namespace btf::engine
