#pragma once
// Integrals of SH products over the (upper) hemisphere and the quadratures
// that compute them exactly.
//
// The hemispherical autocorrelation A_ij = ∫_{z >= 0} y_i(ω) y_j(ω) dω (basis
// of basis.h, local frame: z = surface normal) is the matrix of the frequency
// domain environment shading of DESIGN.md (p = c(v)ᵀ A R c_e): it turns a
// product of two SH expansions into their integral over the directions above
// the surface. On the full sphere the same integral is the identity.
#include <Eigen/Core>

#include <vector>

namespace btf::engine {

// Nodes and weights of a quadrature over directions: ∫ f(ω) dω ≈ Σ w_s f(d_s)
// with d_s unit vectors in the local frame and w_s in steradians.
struct DirectionalQuadrature {
  std::vector<Eigen::Vector3d> directions;
  std::vector<double> weights;

  int size() const { return static_cast<int>(weights.size()); }
  double totalWeight() const;  // 2π (hemisphere) or 4π (sphere), to rounding
};
using HemisphereQuadrature = DirectionalQuadrature;
using SphereQuadrature = DirectionalQuadrature;

// Gauss–Legendre nodes and weights on [a, b] (n >= 1 nodes): exact for
// polynomials of degree <= 2n − 1. Nodes ascending. Relative accuracy ~1e-15.
struct GaussLegendre {
  std::vector<double> nodes;
  std::vector<double> weights;
};
GaussLegendre gaussLegendre(int n, double a, double b);

// Product rule on z >= 0: Gauss–Legendre in z = cos θ on [0, 1] (thetaNodes)
// times phiNodes uniform azimuths φ_j = (j + ½)·2π/phiNodes. Exact for
// p(z)·trig(φ) with deg p <= 2·thetaNodes − 1 and |frequency| < phiNodes; in
// particular for y_i·y_j with both in bands < L when thetaNodes >= L and
// phiNodes >= 2L − 1 (after the φ sum only (1 − z²)^|m| times polynomials in
// z of total degree <= 2L − 2 survive). Nodes never lie on the boundary z = 0.
// Preconditions: thetaNodes >= 1, phiNodes >= 1.
HemisphereQuadrature hemisphereQuadrature(int thetaNodes, int phiNodes);

// The same on the whole sphere (z in [−1, 1]); exact for the same degrees.
SphereQuadrature sphereQuadrature(int thetaNodes, int phiNodes);

// Node counts that make the two rules above exact for every product y_i·y_j
// of functions in bands < `bands`: thetaNodes = bands, phiNodes = 2·bands + 1
// (2·bands − 1 azimuths would do; one more is margin, and costs little).
// Precondition: 1 <= bands <= kMaxShBands.
HemisphereQuadrature hemisphereQuadratureForBands(int bands);
SphereQuadrature sphereQuadratureForBands(int bands);

// A_ij = ∫_{upper hemisphere} y_i y_j dω for i, j < bands², double precision
// (exact quadrature, so only rounding: ~1e-15). Symmetric, positive
// semidefinite, A + A_lower = I, trace = bands²/2. Entries where y_i·y_j is
// even under z → −z (l_i + m_i + l_j + m_j even) are half the sphere integral,
// i.e. ½δ_ij. Precondition: 1 <= bands <= kMaxShBands.
Eigen::MatrixXd hemisphericalAutocorrelation(int bands);

// G_ij = Σ_s w_s y_i(d_s) y_j(d_s) over a given quadrature: the Gram matrix of
// the basis under that rule (the identity for an exact sphere rule, A for an
// exact hemisphere rule). Precondition: 1 <= bands <= kMaxShBands.
Eigen::MatrixXd shGramMatrix(int bands, const DirectionalQuadrature& quadrature);

}  // namespace btf::engine
