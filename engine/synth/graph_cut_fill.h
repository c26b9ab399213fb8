#pragma once
// Graph-cut filling of a region (paper §3.2.2 edge synthesis and §3.2.4
// interior synthesis; patches and seams after Kwatra et al. 2003, "Graphcut
// Textures"). The region is filled patch by patch from the exemplar; every
// region texel carries a similarity error (+∞ while empty), and a candidate
// patch is applied only where its cut lowers the total error of the texels it
// affects. Once the region is full, patches are re-placed over the worst
// texels until the errors fall below the thresholds or the iteration cap.
//
// Each step may cut several candidate patches (the random pick and the next
// best offsets) and keep the one that lowers the errors most; texels of the
// region may be replaceable overlap rather than empty (mask value 2).
//
// Errors are in units of the weighted norm ‖A − B‖ = √(Σ_i w_i (A_i − B_i)²)
// of the full coefficient vectors (the seam cost M of graph_cut.h).
#include "engine/synth/exemplar.h"
#include "engine/synth/graph_cut.h"
#include "engine/synth/patch_search.h"

#include <cstdint>
#include <deque>
#include <span>
#include <vector>

namespace btf::engine {

class ErrorMapBackend;
class RotatedExemplars;

// Where a patch came from: PatchSources entry and the patch origin (texels)
// in that entry's exemplar.
struct PatchPlacement {
  int entry = 0, x = 0, y = 0;
  bool operator==(const PatchPlacement&) const = default;
};

struct FillOptions {
  int patchWidth = 32, patchHeight = 32;  // texels; ≤ exemplar and canvas size
  // Patch of the refinement once the region is full; 0 = the patch above.
  int refinePatchWidth = 0, refinePatchHeight = 0;
  // Convergence: Σ of per-texel errors over the region, and their maximum.
  double maxTotalError = 0;
  double maxTexelError = 0;
  int maxIterations = 500;  // patches tried, applied or not
  // Of those, at most this many once the region is full (refinement); the
  // filling itself is bounded by maxIterations only.
  int maxRefineIterations = 1 << 30;
  // PCA rank of candidate search; 0 = full space. Used by the Exemplar
  // overload; PatchSources carry their own search spaces.
  int searchRank = 0;
  std::uint64_t seed = 1;
  // Candidates within (1 + tolerance)·best error are equally likely.
  double tolerance = 0.1;
  // Refinement: texels within this Chebyshev radius of the worst texel must
  // take the new patch (so the cut cannot keep everything). Besides, every
  // texel's current error is the cost of keeping it (graph_cut.h keepOldCost).
  int coreRadius = 0;
  // Refinement skips a texel after this many rejected patches centred on it.
  int maxAttempts = 3;
  // Diversity: candidate origins within this Chebyshev radius (texels) of an
  // `avoid` placement of the same entry are skipped, unless that leaves no
  // candidate at all (then every offset competes). Tile interiors pass the
  // placements of earlier tiles so that tiles built from the same strips do
  // not all copy the same exemplar block.
  std::vector<PatchPlacement> avoid;
  int avoidRadius = 0;
  // Canvas-sized similarity errors that replaceable region texels (mask value
  // 2, see graphCutFill) start with, e.g. the seam errors of a frame; empty =
  // 0 for all of them. Ignored elsewhere.
  std::vector<double> initialError;
  // How cuts price texels without content (graph_cut.h).
  EmptyTexelCost emptyCost = EmptyTexelCost::kZero;
  // Patches cut per iteration: the random pick above plus the next best
  // offsets of the error maps, at least cutCandidateSpacing texels apart; the
  // cut that lowers the errors most (while filling: the least seam error) is
  // applied. 1 = the random pick alone. A cut costs far less than the error
  // maps, so a few more are cheap.
  int cutCandidates = 1;
  int refineCutCandidates = 1;  // the same once the region is full
  int cutCandidateSpacing = 2;
};

struct FillStats {
  int iterations = 0;
  int patchesApplied = 0;
  int patchesRejected = 0;
  bool filled = false;     // every region texel has content
  bool converged = false;  // filled and both thresholds met
  double totalError = 0;   // Σ per-texel error over the region
  double maxTexelError = 0;
  double seconds = 0;      // wall clock; the only non-deterministic field
};

struct FillResult {
  FillStats stats;
  // Canvas-sized; region texels carry their similarity error, others 0.
  std::vector<double> texelError;
  std::vector<PatchPlacement> placements;  // applied patches, in order
};

// Where patches come from: one or more exemplars (typically quarter turns of
// one, rotated_exemplar.h), each with its candidate search space built once
// (a PCA of 1875-dimensional texels costs seconds, so callers share one
// PatchSources across every region they fill). Candidates of all entries
// compete; a texel taken from entry e records e's TexelSource.
class PatchSources {
public:
  // One unturned exemplar: sources are its own coordinates with 0 turns.
  PatchSources(const Exemplar& exemplar, int searchRank);
  // The given turns (each taken mod 4, no repeats, at least one) of `exemplars`;
  // sources are original-exemplar coordinates with the turn. `exemplars` must
  // outlive this object.
  PatchSources(const RotatedExemplars& exemplars, std::span<const int> turns, int searchRank);

  int count() const { return static_cast<int>(entries_.size()); }
  const Exemplar& exemplar(int entry) const { return *entries_[static_cast<std::size_t>(entry)].exemplar; }
  const SearchSpace& space(int entry) const { return entries_[static_cast<std::size_t>(entry)].space; }
  // Source of texel (x, y) of exemplar(entry).
  TexelSource source(int entry, int x, int y) const;
  int dims() const { return exemplar(0).dims(); }
  // The smallest width and height over the entries (a patch must fit all).
  int minWidth() const;
  int minHeight() const;

private:
  struct Entry {
    const Exemplar* exemplar;
    int turn;
    SearchSpace space;
  };
  const RotatedExemplars* rotated_ = nullptr;
  std::deque<Entry> entries_;  // SearchSpace holds a pointer to its exemplar: never relocated
};

// Fills the texels of `region` (canvas-sized mask) in `canvas`: 0 = fixed
// content, never changed; 1 = fill (cleared first, error +∞); 2 = replaceable
// (its current content stays, with error options.initialError, unless a cut
// gives it a patch's texel: an overlap where a seam may wander instead of
// running along the border of the fixed content). Preconditions: every texel
// of mask 0 or 2 is filled. Canvas dims equal the exemplar's. Same inputs and
// seed give byte-identical canvas and errors. Throws btf::Error on bad sizes,
// mask values or options.
FillResult graphCutFill(const Exemplar& exemplar, Canvas& canvas, std::span<const std::uint8_t> region,
                        const FillOptions& options);

// The same with patches from any entry of `sources` (options.searchRank is
// ignored) and candidate error maps from `backend` (nullptr: the CPU
// reference). Filled texels record their TexelSource in the canvas.
FillResult graphCutFill(const PatchSources& sources, Canvas& canvas, std::span<const std::uint8_t> region,
                        const FillOptions& options, ErrorMapBackend* backend = nullptr);

}  // namespace btf::engine
