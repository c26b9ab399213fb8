#pragma once
// Graph-cut filling of a region (paper §3.2.2 edge synthesis and §3.2.4
// interior synthesis; patches and seams after Kwatra et al. 2003, "Graphcut
// Textures"). The region is filled patch by patch from the exemplar; every
// region texel carries a similarity error (+∞ while empty), and a candidate
// patch is applied only where its cut lowers the total error of the texels it
// affects. Once the region is full, patches are re-placed over the worst
// texels until the errors fall below the thresholds or the iteration cap.
//
// Errors are in units of the weighted norm ‖A − B‖ = √(Σ_i w_i (A_i − B_i)²)
// of the full coefficient vectors (the seam cost M of graph_cut.h).
#include "engine/synth/exemplar.h"

#include <cstdint>
#include <span>
#include <vector>

namespace btf::engine {

struct FillOptions {
  int patchWidth = 32, patchHeight = 32;  // texels; ≤ exemplar and canvas size
  // Convergence: Σ of per-texel errors over the region, and their maximum.
  double maxTotalError = 0;
  double maxTexelError = 0;
  int maxIterations = 500;  // patches tried, applied or not
  int searchRank = 0;       // PCA rank of candidate search; 0 = full space
  std::uint64_t seed = 1;
  // Candidates within (1 + tolerance)·best error are equally likely.
  double tolerance = 0.1;
  // Refinement: texels within this Chebyshev radius of the worst texel must
  // take the new patch (so the cut cannot keep everything). Besides, every
  // texel's current error is the cost of keeping it (graph_cut.h keepOldCost).
  int coreRadius = 0;
  // Refinement skips a texel after this many rejected patches centred on it.
  int maxAttempts = 3;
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
};

// Fills the texels of `region` (canvas-sized mask, 1 = fill) in `canvas`.
// Preconditions: every texel outside the region is filled (it is fixed content
// and never changed); region texels are cleared first. Canvas dims equal the
// exemplar's. Same inputs and seed give byte-identical canvas and errors.
// Throws btf::Error on bad sizes or options.
FillResult graphCutFill(const Exemplar& exemplar, Canvas& canvas, std::span<const std::uint8_t> region,
                        const FillOptions& options);

}  // namespace btf::engine
