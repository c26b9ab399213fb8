// Min-cut seams (Kwatra et al. 2003, "Graphcut Textures", §3.1, the
// matching-quality cost M; paper §3.2.2) solved with Boost.Graph's
// Boykov–Kolmogorov max-flow, which suits the short, grid-shaped graphs of
// patch overlaps.
#include "engine/synth/graph_cut.h"

#include "engine/synth/exemplar.h"
#include "engine/graph/max_flow.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cmath>

namespace btf::engine {

SeamCut cutSeam(const SeamInput& in, EmptyTexelCost emptyCost) {
  const std::size_t n = static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  const std::size_t values = n * static_cast<std::size_t>(in.dims);
  if (in.width <= 0 || in.height <= 0 || in.dims <= 0) fail("graph cut: window {}×{}×{} must be positive", in.width, in.height, in.dims);
  if (in.oldValues.size() != values || in.newValues.size() != values || in.hasOld.size() != n ||
      in.weights.size() != static_cast<std::size_t>(in.dims) || (!in.constraints.empty() && in.constraints.size() != n) ||
      (!in.keepOldCost.empty() && in.keepOldCost.size() != n))
    fail("graph cut: inputs do not match the {}×{} window of {} coefficients", in.width, in.height, in.dims);

  SeamCut cut;
  cut.difference.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    if (in.hasOld[i])
      cut.difference[i] = static_cast<float>(std::sqrt(weightedSquaredDistance(
          in.oldValues.data() + i * in.dims, in.newValues.data() + i * in.dims, in.weights.data(), in.dims)));

  auto constraint = [&](std::size_t i) {
    if (!in.hasOld[i]) return SeamConstraint::kTakeNew;
    return in.constraints.empty() ? SeamConstraint::kFree : in.constraints[i];
  };
  for (std::size_t i = 0; i < n; ++i)
    if (!in.hasOld[i] && !in.constraints.empty() && in.constraints[i] == SeamConstraint::kKeepOld)
      fail("graph cut: texel ({}, {}) must keep old content but has none", i % in.width, i / in.width);

  // Vertices 0..n-1 are texels, n the source (old), n+1 the sink (new).
  MaxFlowGraph<double> g(n);
  const std::size_t source = g.source(), sink = g.sink();
  double total = 0;
  const bool extend = emptyCost == EmptyTexelCost::kExtendOld;
  // ‖A(s) − B(t)‖ for a filled s beside an empty t (kExtendOld), else 0.
  auto extendedShare = [&](std::size_t s, std::size_t t) {
    if (!extend || !in.hasOld[s] || in.hasOld[t]) return 0.0;
    return std::sqrt(weightedSquaredDistance(in.oldValues.data() + s * in.dims, in.newValues.data() + t * in.dims,
                                             in.weights.data(), in.dims));
  };
  auto linkNeighbours = [&](std::size_t a, std::size_t b) {
    const double m =
        static_cast<double>(cut.difference[a]) + cut.difference[b] + extendedShare(a, b) + extendedShare(b, a);
    total += m;
    g.addEdgePair(a, b, m, m);
  };
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * in.width + x;
      if (x + 1 < in.width) linkNeighbours(i, i + 1);
      if (y + 1 < in.height) linkNeighbours(i, i + in.width);
    }
  for (std::size_t i = 0; i < in.keepOldCost.size(); ++i) {
    const double c = in.keepOldCost[i];
    if (!std::isfinite(c) || c < 0) fail("graph cut: keep-old cost {} at texel {} must be finite and ≥ 0", c, i);
    if (c > 0) g.addEdgePair(i, sink, c, 0);
    total += c;
  }
  // Larger than any finite cut: an "infinite" t-link that is still exact
  // floating-point arithmetic inside the solver.
  const double infinite = 2 * total + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const SeamConstraint c = constraint(i);
    if (c == SeamConstraint::kKeepOld) g.addEdgePair(source, i, infinite, 0);
    if (c == SeamConstraint::kTakeNew) g.addEdgePair(i, sink, infinite, 0);
  }

  cut.cost = g.solve();
  if (cut.cost >= infinite) fail("graph cut: the hard constraints conflict (a keep-old texel is tied to a take-new one)");

  // The sink tree (white) is the new side; free (gray) texels are reachable from
  // neither terminal, and either label gives a minimum cut, so they stay old.
  cut.takesNew.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    cut.takesNew[i] = g.side(i) == FlowSide::kSink ? 1 : 0;

  cut.seamError.assign(n, 0.0f);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * in.width + x;
      auto mark = [&](std::size_t j) {
        if (cut.takesNew[i] != cut.takesNew[j]) {
          cut.seamError[i] = std::max(cut.seamError[i], cut.difference[i]);
          cut.seamError[j] = std::max(cut.seamError[j], cut.difference[j]);
          // An empty texel carries the extended share of the old side it meets.
          cut.seamError[i] = std::max(cut.seamError[i], static_cast<float>(extendedShare(j, i)));
          cut.seamError[j] = std::max(cut.seamError[j], static_cast<float>(extendedShare(i, j)));
        }
      };
      if (x + 1 < in.width) mark(i + 1);
      if (y + 1 < in.height) mark(i + in.width);
    }
  return cut;
}

}  // namespace btf::engine
