#pragma once
// The seam between existing canvas content A ("old") and a new patch B over a
// window, by s-t min-cut (Kwatra et al. 2003, "Graphcut Textures", §3.1;
// paper §3.2.2). Every pair of 4-neighbours (s, t) in the window is joined by
// an undirected edge of the matching-quality cost
//   M(s, t) = ‖A(s) − B(s)‖ + ‖A(t) − B(t)‖,   ‖v‖ = √(Σ_i w_i v_i²),
// on the full weighted coefficient vectors. The source stands for the old
// content, the sink for the new patch; hard constraints are infinite t-links.
// A texel without old content contributes 0 to M (there is nothing to differ
// from) and must take the new patch.
#include <cstdint>
#include <span>
#include <vector>

namespace btf::engine {

enum class SeamConstraint : std::uint8_t {
  kFree = 0,
  kKeepOld,  // tied to the source: e.g. a fixed frame, already-final texels
  kTakeNew,  // tied to the sink: e.g. empty texels, the patch centre
};

// A width×height window; texel (x, y) at index y·width + x, its vector at
// index·dims. Spans must outlive the call.
struct SeamInput {
  int width = 0, height = 0, dims = 0;
  std::span<const float> oldValues;        // width·height·dims (ignored where !hasOld)
  std::span<const std::uint8_t> hasOld;    // width·height; 0 → the texel must take new
  std::span<const float> newValues;        // width·height·dims
  std::span<const float> weights;          // dims, ≥ 0
  std::span<const SeamConstraint> constraints;  // width·height, or empty (all free)
  // Optional data term, width·height finite values ≥ 0 (or empty): the cost of
  // a texel keeping its old content, a t-link to the sink. Refinement passes
  // the texel's current similarity error, so the cut minimises new seam cost
  // plus the old error left in place.
  std::span<const double> keepOldCost;
};

struct SeamCut {
  std::vector<std::uint8_t> takesNew;  // width·height labels: 1 = new patch
  // Σ M(s, t) over the 4-neighbour pairs with different labels, plus
  // keepOldCost of the texels left old (the max-flow value), in units of the
  // weighted norm.
  double cost = 0;
  // Per texel: ‖A(s) − B(s)‖ where s touches a cut edge (its share of M),
  // 0 elsewhere. Same units as cost.
  std::vector<float> seamError;
  // Per texel ‖A(s) − B(s)‖ (0 where there is no old content).
  std::vector<float> difference;
};

// How an edge (s, t) prices the texel t that has no old content.
enum class EmptyTexelCost : std::uint8_t {
  // Kwatra et al.: t contributes 0, M = ‖A(s) − B(s)‖. A cut beside empty
  // texels then costs half of one through filled overlap, so seams hug the
  // empty region (in a tile interior: the frame's inner border, whatever the
  // patch holds there).
  kZero = 0,
  // The old content continued into t: M = ‖A(s) − B(s)‖ + ‖A(s) − B(t)‖, the
  // second term standing in for the missing ‖A(t) − B(t)‖. t's seamError is
  // then that second term (the share it carries), where the cut passes.
  kExtendOld,
};

// Throws btf::Error when sizes disagree or a texel is constrained to keep old
// content it does not have. A texel with both constraints cannot exist (one
// enum value each), and a window with no constraint at all keeps everything old
// at cost 0.
SeamCut cutSeam(const SeamInput& input, EmptyTexelCost emptyCost = EmptyTexelCost::kZero);

}  // namespace btf::engine
