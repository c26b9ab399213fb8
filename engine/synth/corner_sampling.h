#pragma once
// Step 1 of the four-step tile synthesis: corner sampling (paper §3.2.1).
//
// Every edge colour c gets a pair of corner samples, h/2 × h blocks of the
// unturned exemplar (the paper avoids turning them): the LEFT sample L_c is
// strip columns s < h/2 and the RIGHT sample R_c strip columns s ≥ w − h/2 of
// the strip of colour c, which edge synthesis later completes between them.
// Each sample is cut by the strip's centre line into a half-A quarter (t ≥ h/2)
// and a half-B quarter (t < h/2). With the geometry of tile_frame.h, the
// quarters that meet at a tile corner are
//
//                 start of the side after the corner   end of the side before it
//      '+' side:  L_c, half A                          R_c, half A
//      '−' side:  R_c, half B (turned by 2)            L_c, half B (turned by 2)
//
// Colours and signs are free on both sides of a corner (every combination
// occurs, in Planar16 as well as in Surface96), so all (2C)² end × start
// pairs must join well. The samples are chosen by seeded coordinate descent:
// each sample in turn takes, among `candidates` random positions, the one that
// minimises the summed min-cut costs of all joins it takes part in; a few
// rounds of this. The final joins are kept, and frame construction reuses
// their cuts (tile_frame.h).
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_frame.h"
#include "engine/tiling/canonical_arrangement.h"

#include <cstdint>
#include <span>
#include <vector>

namespace btf::engine {

// A corner sample: the h/2 × h block of the unturned exemplar at (x, y).
struct CornerSample {
  int x = 0, y = 0;
  bool operator==(const CornerSample&) const = default;
};

// Both corner samples of `colour` given by the user (synthesis_constraints.h):
// placed first, never moved by the coordinate descent.
struct CornerConstraint {
  int colour = 0;
  CornerSample left, right;
  bool operator==(const CornerConstraint&) const = default;
};

struct CornerSamplingOptions {
  int colours = kDefaultWangColours;
  int candidates = 48;  // random positions tried per sample and round
  int rounds = 2;       // coordinate-descent sweeps over all samples
  std::uint64_t seed = 1;
};

class CornerSampling final : public CornerJoins {
public:
  // Throws btf::Error when the exemplar is smaller than a sample or the
  // options are out of range (colours in [1, kMaxWangColours], candidates ≥ 1,
  // rounds ≥ 0, fixed samples inside the exemplar, one pair per colour).
  // `fixed`: at most one pair per colour; the random streams of the other
  // samples do not depend on it, so without fixed samples the result is the
  // unconstrained one.
  CornerSampling(const RotatedExemplars& exemplars, const TileGeometry& geometry, const CornerSamplingOptions& options,
                 std::span<const CornerConstraint> fixed = {});

  int colours() const { return static_cast<int>(left_.size()); }
  CornerSample left(int colour) const { return left_[static_cast<std::size_t>(colour)]; }
  CornerSample right(int colour) const { return right_[static_cast<std::size_t>(colour)]; }
  // A w × h strip of each colour with only its two corner samples filled
  // (kNoSource elsewhere): the input of edge synthesis.
  const std::vector<EdgeStrip>& partialStrips() const { return strips_; }

  const CornerJoin& join(SideSignature end, SideSignature start) const override;
  // Σ of the join costs over every end × start combination (what was minimised).
  double totalCost() const;
  // The largest single join cost.
  double worstCost() const;

private:
  int quarterIndex(SideSignature side) const { return 2 * side.colour + (side.plus ? 0 : 1); }
  void placeSample(int colour, bool left, CornerSample sample);
  CornerJoin joinOf(int endQuarter, int startQuarter) const;

  const RotatedExemplars* exemplars_;
  TileGeometry geometry_;
  std::vector<CornerSample> left_, right_;
  std::vector<EdgeStrip> strips_;
  std::vector<CornerJoin> joins_;  // [endQuarter · 2C + startQuarter]
};

}  // namespace btf::engine
