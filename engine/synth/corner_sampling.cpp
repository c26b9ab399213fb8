// Corner sampling (paper §3.2.1): pairs of h/2 × h corner samples per edge
// colour, chosen so that every pair of quarters that will meet at a tile
// corner joins along a low-cost graph cut (Kwatra et al. 2003 seam cost, the
// metric of exemplar.h). See the header for which quarters meet.
#include "engine/synth/corner_sampling.h"

#include "engine/synth/patch_search.h"
#include "engine/util/error.h"

#include <algorithm>
#include <limits>

namespace btf::engine {

namespace {

// One of the 2C samples: colour c, left (L_c) or right (R_c).
struct Slot {
  int colour = 0;
  bool left = true;
};

// The quarters a sample provides (tile_frame.h geometry, table in the
// header): L_c is the start of a '+' side and the end of a '−' side, R_c the
// start of a '−' side and the end of a '+' side. Quarter index 2c + (− ? 1 : 0).
bool providesStart(const Slot& slot, int quarter) { return quarter == 2 * slot.colour + (slot.left ? 0 : 1); }
bool providesEnd(const Slot& slot, int quarter) { return quarter == 2 * slot.colour + (slot.left ? 1 : 0); }

}  // namespace

CornerSampling::CornerSampling(const RotatedExemplars& exemplars, const TileGeometry& geometry,
                               const CornerSamplingOptions& options, std::span<const CornerConstraint> fixedSamples)
    : exemplars_(&exemplars), geometry_(geometry) {
  geometry.validate();
  if (options.colours < 1 || options.colours > kMaxWangColours)
    fail("corner sampling: colour count {} is outside [1, {}]", options.colours, kMaxWangColours);
  if (options.candidates < 1 || options.rounds < 0)
    fail("corner sampling: candidates ({}) must be ≥ 1 and rounds ({}) ≥ 0", options.candidates, options.rounds);
  const Exemplar& e = exemplars.original();
  const int n = geometry.half(), h = geometry.edgeHeight, w = geometry.tileSize;
  if (e.width() < n || e.height() < h)
    fail("corner sampling: the {}×{} exemplar is smaller than a {}×{} corner sample", e.width(), e.height(), n, h);
  const int colours = options.colours;
  const int quarters = 2 * colours;

  strips_.assign(static_cast<std::size_t>(colours), EdgeStrip{});
  for (EdgeStrip& strip : strips_) {
    strip.width = w;
    strip.height = h;
    strip.texels.assign(static_cast<std::size_t>(w) * h, kNoSource);
    strip.error.assign(static_cast<std::size_t>(w) * h, 0.0);
  }
  left_.assign(static_cast<std::size_t>(colours), CornerSample{});
  right_.assign(static_cast<std::size_t>(colours), CornerSample{});

  std::vector<Slot> slots;
  for (int c = 0; c < colours; ++c) {
    slots.push_back({c, true});
    slots.push_back({c, false});
  }
  auto randomSample = [&](std::uint64_t salt) {
    const std::uint64_t r = mixSeed(options.seed, salt);
    return CornerSample{static_cast<int>(mixSeed(r, 1) % static_cast<std::uint64_t>(e.width() - n + 1)),
                        static_cast<int>(mixSeed(r, 2) % static_cast<std::uint64_t>(e.height() - h + 1))};
  };
  std::vector<std::uint8_t> fixed(static_cast<std::size_t>(colours), 0);
  for (const CornerConstraint& f : fixedSamples) {
    if (f.colour < 0 || f.colour >= colours)
      fail("corner sampling: fixed samples of colour {} are outside the {} colours", f.colour, colours);
    if (fixed[static_cast<std::size_t>(f.colour)])
      fail("corner sampling: colour {} has fixed samples twice", f.colour);
    for (const CornerSample& sample : {f.left, f.right})
      if (sample.x < 0 || sample.y < 0 || sample.x + n > e.width() || sample.y + h > e.height())
        fail("corner sampling: fixed sample ({}, {}) of colour {} is not a {}×{} block inside the {}×{} exemplar",
             sample.x, sample.y, f.colour, n, h, e.width(), e.height());
    fixed[static_cast<std::size_t>(f.colour)] = 1;
  }
  // Start from one random position per sample (the fixed ones where given).
  for (std::size_t s = 0; s < slots.size(); ++s) placeSample(slots[s].colour, slots[s].left, randomSample(s));
  for (const CornerConstraint& f : fixedSamples) {
    placeSample(f.colour, true, f.left);
    placeSample(f.colour, false, f.right);
  }

  auto slotCost = [&](const Slot& slot) {
    double cost = 0;
    for (int end = 0; end < quarters; ++end)
      for (int start = 0; start < quarters; ++start)
        if (providesEnd(slot, end) || providesStart(slot, start)) cost += joinOf(end, start).cost;
    return cost;
  };
  for (int round = 0; round < options.rounds; ++round)
    for (std::size_t s = 0; s < slots.size(); ++s) {
      const Slot& slot = slots[s];
      if (fixed[static_cast<std::size_t>(slot.colour)]) continue;
      CornerSample best = slot.left ? left(slot.colour) : right(slot.colour);
      double bestCost = slotCost(slot);
      for (int k = 0; k < options.candidates; ++k) {
        const CornerSample candidate =
            randomSample(slots.size() + (static_cast<std::uint64_t>(round) * slots.size() + s) * options.candidates + k);
        placeSample(slot.colour, slot.left, candidate);
        const double cost = slotCost(slot);
        if (cost < bestCost) {
          bestCost = cost;
          best = candidate;
        }
      }
      placeSample(slot.colour, slot.left, best);
    }

  joins_.reserve(static_cast<std::size_t>(quarters) * quarters);
  for (int end = 0; end < quarters; ++end)
    for (int start = 0; start < quarters; ++start) joins_.push_back(joinOf(end, start));
}

void CornerSampling::placeSample(int colour, bool left, CornerSample sample) {
  (left ? left_ : right_)[static_cast<std::size_t>(colour)] = sample;
  EdgeStrip& strip = strips_[static_cast<std::size_t>(colour)];
  const int n = geometry_.half(), s0 = left ? 0 : geometry_.tileSize - n;
  for (int t = 0; t < geometry_.edgeHeight; ++t)
    for (int i = 0; i < n; ++i)
      strip.texels[static_cast<std::size_t>(t) * strip.width + s0 + i] = {
          static_cast<std::uint16_t>(sample.x + i), static_cast<std::uint16_t>(sample.y + t), 0};
}

CornerJoin CornerSampling::joinOf(int endQuarter, int startQuarter) const {
  return cornerJoinCut(*exemplars_, geometry_, strips_[static_cast<std::size_t>(endQuarter / 2)], endQuarter % 2 == 0,
                       strips_[static_cast<std::size_t>(startQuarter / 2)], startQuarter % 2 == 0);
}

const CornerJoin& CornerSampling::join(SideSignature end, SideSignature start) const {
  if (end.colour < 0 || end.colour >= colours() || start.colour < 0 || start.colour >= colours())
    fail("corner sampling: colours {} and {} are outside the {} sampled", end.colour, start.colour, colours());
  return joins_[static_cast<std::size_t>(quarterIndex(end) * 2 * colours() + quarterIndex(start))];
}

double CornerSampling::totalCost() const {
  double total = 0;
  for (const CornerJoin& j : joins_) total += j.cost;
  return total;
}

double CornerSampling::worstCost() const {
  double worst = 0;
  for (const CornerJoin& j : joins_) worst = std::max(worst, j.cost);
  return worst;
}

}  // namespace btf::engine
