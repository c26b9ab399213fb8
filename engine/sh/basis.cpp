#include "engine/sh/basis.h"

#include "engine/util/error.h"

#include <array>
#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

// K_l^m (with the √2 for m > 0 folded in), tabulated once per process.
struct Normalisation {
  std::array<double, kMaxShBands * kMaxShBands> k{};
  Normalisation() {
    for (int l = 0; l < kMaxShBands; ++l) {
      for (int m = 0; m <= l; ++m) {
        double ratio = 1.0;  // (l-m)!/(l+m)!
        for (int i = l - m + 1; i <= l + m; ++i) ratio /= i;
        double value = std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi) * ratio);
        if (m > 0) value *= std::numbers::sqrt2;
        k[static_cast<std::size_t>(l * kMaxShBands + m)] = value;
      }
    }
  }
};

const Normalisation& normalisation() {
  static const Normalisation table;
  return table;
}

}  // namespace

Eigen::Vector3d directionFromAngles(double thetaRad, double phiRad) {
  return {std::sin(thetaRad) * std::cos(phiRad), std::sin(thetaRad) * std::sin(phiRad),
          std::cos(thetaRad)};
}

void evalSh(int bands, const Eigen::Vector3d& dir, double* out) {
  BTF_CHECK(bands >= 1 && bands <= kMaxShBands);
  const double norm = dir.norm();
  BTF_CHECK(norm > 0 && std::isfinite(norm));
  const double x = dir.x() / norm, y = dir.y() / norm, z = dir.z() / norm;
  const auto& k = normalisation().k;

  // c_m + i s_m = (x + i y)^m = sin^m θ (cos mφ + i sin mφ).
  double cm = 1.0, sm = 0.0;
  // pmm = P̃_m^m = (2m-1)!!, the Legendre function divided by sin^m θ.
  double pmm = 1.0;
  for (int m = 0; m < bands; ++m) {
    if (m > 0) {
      const double c = cm * x - sm * y;
      sm = cm * y + sm * x;
      cm = c;
      pmm *= 2.0 * m - 1.0;
    }
    double p0 = pmm;                 // P̃_{l-2}^m
    double p1 = z * (2.0 * m + 1.0) * pmm;  // P̃_{l-1}^m
    for (int l = m; l < bands; ++l) {
      double p;
      if (l == m) {
        p = pmm;
      } else if (l == m + 1) {
        p = p1;
      } else {
        p = ((2.0 * l - 1.0) * z * p1 - (l + m - 1.0) * p0) / (l - m);
        p0 = p1;
        p1 = p;
      }
      const double kp = k[static_cast<std::size_t>(l * kMaxShBands + m)] * p;
      if (m == 0) {
        out[shIndex(l, 0)] = kp;
      } else {
        out[shIndex(l, m)] = kp * cm;
        out[shIndex(l, -m)] = kp * sm;
      }
    }
  }
}

Eigen::VectorXd evalSh(int bands, const Eigen::Vector3d& dir) {
  Eigen::VectorXd out(shCount(bands));
  evalSh(bands, dir, out.data());
  return out;
}

Eigen::MatrixXd shBasisMatrix(int bands, std::span<const Eigen::Vector3d> dirs) {
  const int k = shCount(bands);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(dirs.size()), k);
  Eigen::VectorXd row(k);
  for (std::size_t s = 0; s < dirs.size(); ++s) {
    evalSh(bands, dirs[s], row.data());
    y.row(static_cast<Eigen::Index>(s)) = row.transpose();
  }
  return y;
}

}  // namespace btf::engine
