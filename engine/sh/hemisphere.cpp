// Exact product quadratures on the sphere and hemisphere, and the
// hemispherical autocorrelation matrix of the SH basis.
//
// Why a product rule in z = cos θ: on the sphere, dω = dz dφ, and a real SH
// y_{l,m} is K·P̃_l^m(z)·(1 − z²)^{|m|/2}·trig(mφ) with P̃ a polynomial of
// degree l − |m|. The φ sum over N uniform azimuths integrates trig(kφ)
// exactly for |k| < N, so of a product y_i·y_j only the terms with |m_i| =
// |m_j| survive, and those are polynomials in z of degree <= l_i + l_j. Gauss–
// Legendre in z (nodes by Newton's method on P_n, as in Press et al.,
// "Numerical Recipes", 3rd ed., §4.6) is exact for degree 2n − 1, on [0, 1] as
// on [−1, 1]. The A matrix is the hemispherical integral of the frequency-
// domain environment shading (the seed paper, §4.2; Sloan et al.,
// "Precomputed Radiance Transfer", SIGGRAPH 2002).
#include "engine/sh/hemisphere.h"

#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::engine {
namespace {

// Legendre P_n(x) and its derivative by the three-term recurrence.
void legendreWithDerivative(int n, double x, double& p, double& dp) {
  double p0 = 1.0, p1 = x;
  if (n == 0) {
    p = 1.0;
    dp = 0.0;
    return;
  }
  for (int k = 2; k <= n; ++k) {
    const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = pk;
  }
  p = p1;
  // (1 − x²) P_n' = n (P_{n−1} − x P_n); nodes are interior, so 1 − x² > 0.
  dp = n * (p0 - x * p1) / (1.0 - x * x);
}

// Product rule over z in [zMin, zMax] × uniform φ.
DirectionalQuadrature productRule(int thetaNodes, int phiNodes, double zMin, double zMax) {
  if (thetaNodes < 1 || phiNodes < 1) {
    fail("direction quadrature: need at least one node in z and φ (got {} × {})", thetaNodes, phiNodes);
  }
  const GaussLegendre zRule = gaussLegendre(thetaNodes, zMin, zMax);
  const double phiStep = 2.0 * std::numbers::pi / phiNodes;
  DirectionalQuadrature out;
  out.directions.reserve(static_cast<std::size_t>(thetaNodes) * static_cast<std::size_t>(phiNodes));
  out.weights.reserve(out.directions.capacity());
  for (int i = 0; i < thetaNodes; ++i) {
    const double z = zRule.nodes[static_cast<std::size_t>(i)];
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double w = zRule.weights[static_cast<std::size_t>(i)] * phiStep;
    for (int j = 0; j < phiNodes; ++j) {
      // Half-step offset keeps the rule symmetric under φ → −φ (y → −y).
      const double phi = (j + 0.5) * phiStep;
      out.directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
      out.weights.push_back(w);
    }
  }
  return out;
}

void checkBands(int bands) {
  if (bands < 1 || bands > kMaxShBands) {
    fail("SH hemisphere integrals: bands = {} is outside 1..{}", bands, kMaxShBands);
  }
}

}  // namespace

double DirectionalQuadrature::totalWeight() const {
  double sum = 0.0;
  for (double w : weights) sum += w;
  return sum;
}

GaussLegendre gaussLegendre(int n, double a, double b) {
  if (n < 1) fail("Gauss-Legendre: need n >= 1 nodes (got {})", n);
  if (!(b > a)) fail("Gauss-Legendre: empty interval [{}, {}]", a, b);
  GaussLegendre out;
  out.nodes.resize(static_cast<std::size_t>(n));
  out.weights.resize(static_cast<std::size_t>(n));
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  // Roots are symmetric about 0: solve for the positive half, mirror the rest.
  for (int i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's initial guess for the i-th largest root; Newton converges
    // quadratically from it for every n.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double p = 0.0, dp = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      legendreWithDerivative(n, x, p, dp);
      const double step = p / dp;
      x -= step;
      if (std::abs(step) <= 1e-16) break;
    }
    legendreWithDerivative(n, x, p, dp);
    const double weight = 2.0 / ((1.0 - x * x) * dp * dp);
    // i-th largest root → ascending position n−1−i; its mirror → position i.
    const auto hi = static_cast<std::size_t>(n - 1 - i), lo = static_cast<std::size_t>(i);
    out.nodes[hi] = mid + half * x;
    out.nodes[lo] = mid - half * x;
    out.weights[hi] = half * weight;
    out.weights[lo] = half * weight;
  }
  if (n % 2 == 1) out.nodes[static_cast<std::size_t>(n / 2)] = mid;  // the root 0, exactly
  return out;
}

HemisphereQuadrature hemisphereQuadrature(int thetaNodes, int phiNodes) {
  return productRule(thetaNodes, phiNodes, 0.0, 1.0);
}

SphereQuadrature sphereQuadrature(int thetaNodes, int phiNodes) {
  return productRule(thetaNodes, phiNodes, -1.0, 1.0);
}

HemisphereQuadrature hemisphereQuadratureForBands(int bands) {
  checkBands(bands);
  return hemisphereQuadrature(bands, 2 * bands + 1);
}

SphereQuadrature sphereQuadratureForBands(int bands) {
  checkBands(bands);
  return sphereQuadrature(bands, 2 * bands + 1);
}

Eigen::MatrixXd shGramMatrix(int bands, const DirectionalQuadrature& quadrature) {
  checkBands(bands);
  BTF_CHECK(quadrature.directions.size() == quadrature.weights.size());
  const Eigen::MatrixXd y = shBasisMatrix(bands, quadrature.directions);
  const Eigen::Map<const Eigen::VectorXd> w(quadrature.weights.data(), quadrature.size());
  Eigen::MatrixXd gram = y.transpose() * (w.asDiagonal() * y);
  // The product is symmetric in exact arithmetic; make it so in floating point.
  return 0.5 * (gram + gram.transpose());
}

Eigen::MatrixXd hemisphericalAutocorrelation(int bands) {
  return shGramMatrix(bands, hemisphereQuadratureForBands(bands));
}

}  // namespace btf::engine
