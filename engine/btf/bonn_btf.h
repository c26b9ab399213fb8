#pragma once
// Bonn UBO2014 / BTFDBB binary .btf files, SVD-compressed: FMF (one SVD of
// all channels: "!FMF06FC", "!FMF06FCR", "!FMF12FCER") and DFMF (one SVD per
// decorrelated channel: "!DFMF08FCR"). Layout facts in notes/btf_formats.md.
//
// Conventions where the public readers disagree or are silent:
//  - Texel order: xy = y·W + x (zeroeffects btf.hh), not btflib's MATLAB
//    column-major sub2ind. btf.hh also flips rows after loading; we do not:
//    readRows row y is the file's texel row y.
//  - The header Size counts the bytes from the Size field through the channel
//    names (btf.hh's check); the per-view light lists must all be equal
//    (angles within 1e-4 rad), as btflib requires.
//  - DFMF U has rows = L·V (btf.hh assumes L·L, i.e. L = V).
//  - Colour model 11 (Ylog-U/Y-V/Y): Y = exp(c0) − 1e-5, U = c1·Y + 1e-5,
//    V = c2·Y + 1e-5, RGB = YUV rows (1,0,1.13983), (1,−0.39465,−0.5806),
//    (1,2.03211,0) as btf.hh, but without its clamp to [0, 1] (HDR values > 1
//    are real radiance). Model 0 is RGB as stored. Others are rejected.
//  - FMF with dynamic-range reduction: value = exp(v) − 1e-5.
//  - cosine_flag (Version > 1) = 1 means cos θ_l is already multiplied in; when
//    it is 0 we multiply by cos θ_l so the values follow DESIGN.md. Without the
//    field (Version ≤ 1) the data are taken as measured radiance (cos included).
#include "engine/btf/btf_source.h"

#include <Eigen/Core>

#include <vector>

namespace btf::engine {

class BonnBtfSource final : public BtfSource {
public:
  // Loads the SVD factors (as float) and checks every count and the file
  // length. Throws btf::Error naming the file and the problem.
  static std::unique_ptr<BonnBtfSource> open(const std::filesystem::path& path);

  int width() const override { return width_; }
  int height() const override { return height_; }
  const DirectionSet& lights() const override { return lights_; }
  const DirectionSet& views() const override { return views_; }
  // One GEMM per row block (and channel for DFMF): U·SxVᵀ.
  void readRows(int y0, int y1, float* out) const override;
  std::string description() const override;
  nlohmann::json info() const override;

private:
  BonnBtfSource() = default;

  // One SVD: u rows in our [channel][view][light] order (FMF: 3·V·L rows;
  // DFMF: V·L rows per channel), sxv is k × texels (texel y·W + x per column).
  struct Factors {
    Eigen::MatrixXf u;
    Eigen::MatrixXf sxv;
  };

  std::filesystem::path path_;
  std::string signature_;
  int width_ = 0, height_ = 0;
  DirectionSet lights_, views_;
  bool dfmf_ = false;
  int colorModel_ = 0;
  bool dynamicRangeReduction_ = false;
  bool multiplyCosine_ = false;
  int scalarSize_ = 0;
  std::vector<Factors> factors_;  // 1 (FMF) or 3 (DFMF)
  std::vector<float> cosLight_;   // cos θ_l per light, when multiplyCosine_
  std::uint32_t version_ = 0;
  std::size_t rotations_ = 0;
};

// True when `path` starts with one of the Bonn signatures above.
bool looksLikeBonnBtf(const std::filesystem::path& path);

}  // namespace btf::engine
