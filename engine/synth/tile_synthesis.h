#pragma once
// Wang BTF tile synthesis (paper §3.2): the four-step method — corner
// sampling (corner_sampling.h), edge synthesis (edge_strips.h), frame
// construction (tile_frame.h), interior synthesis (tile_interior.h) — or the
// diamond baseline of Cohen et al. 2003 (diamond_tiles.h), for the canonical
// tile arrangement of any topology (canonical_arrangement.h: Planar16 or
// Surface96). The result references exemplar texels and their quarter turns
// (tile_set.h); packing into a file is btftiles_file.h's job.
#include "engine/synth/corner_sampling.h"
#include "engine/synth/edge_strips.h"
#include "engine/synth/graph_cut.h"
#include "engine/synth/graph_cut_fill.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_interior.h"
#include "engine/synth/tile_set.h"

#include <cstdint>
#include <string>
#include <vector>

namespace btf::engine {

class ErrorMapBackend;
struct SynthesisConstraints;

struct TileSynthesisOptions {
  TileSet set = TileSet::Surface96;
  int colours = kDefaultWangColours;
  int tileSize = 64;    // w, texels
  int edgeHeight = 16;  // h, texels, even, < w (the feature size)
  std::string method = "four-step";  // or "diamond"
  std::uint64_t seed = 1;
  int searchRank = 32;  // PCA rank of candidate search; 0 = full coefficient space
  // Convergence thresholds of every graph-cut fill, relative to the exemplar's
  // own seam scale (exemplarSeamScale: the mean weighted norm between
  // 4-neighbour texels of the exemplar): refinement stops once no region texel
  // exceeds maxTexelError × scale and their mean is ≤ maxTotalError × scale
  // (i.e. the total is ≤ maxTotalError × scale × region texels).
  double maxTexelError = 1.0;
  double maxTotalError = 0.1;
  // Graph-cut patch (texels); strips use patchSize × h; clamped to w. The
  // default w-sized patch fills the interior with one cut against the whole
  // frame, then refines. Measured on the synthetic presets (128², 5×5 bands,
  // Planar16, before interior diversity): seam ratio vs 32 lower on holes
  // (1.41 vs 1.47) and reactdiffuse (2.41 vs 2.81), higher on wrinkles (1.11
  // vs 1.08) and floortile (1.05 vs 1.02), and the interiors are ~5× faster.
  // A smaller refinePatchSize (16, 24) did not change the seam ratios.
  int patchSize = 64;
  int refinePatches = 4;     // refinement patches per region once it is full (the cost knob)
  int refinePatchSize = 0;   // interior refinement patch (texels, square); 0 = patchSize
  int cornerCandidates = 48; // random positions tried per corner sample and round
  int cornerRounds = 2;
  // Exemplar turns patches may come from: 1 → unturned only (paper §3.2.2),
  // 2 → 0 and 2 quarter turns, 4 → all four.
  int patchTurns = 1;
  double tolerance = 0.1;  // candidates within (1 + tolerance)·best are equally likely
  // Interior diversity: a tile's interior patches keep their exemplar origin
  // at least this far (Chebyshev, texels) from the first interior patch of
  // every earlier tile; −1 = automatic (the offsets shared out among the
  // tiles, at most h/2), 0 = off. Without it, tiles whose frames come from
  // the same strips all copy the same best-matching block. With constraints
  // (synthesizeTiles overload below) a tile may not depend on other tiles, so
  // there each tile avoids a seeded three quarters of the candidate origins
  // instead (seededInteriorAvoid), squares of this radius.
  int interiorAvoidRadius = -1;
  // Inner rows of each side's half (of h/2) that the interior's cut may
  // replace (tile_interior.h); 0 = the paper's fixed frame, −1 = automatic
  // (h/2 − 1: only the outermost row of each side stays fixed). Must stay
  // below h/2.
  int frameOverlap = -1;
  // Patches cut while filling an interior: the random pick and the next best
  // offsets of the error maps; the cut with the least seam error is applied
  // (graph_cut_fill.h cutCandidates; refinement cuts one). 1 = the paper.
  int interiorCutCandidates = 8;
  int edgeCutCandidates = 8;  // the same for the strips between corner samples
  // How every cut prices texels that are still empty (graph_cut.h); with
  // kZero the interior's seam hugs the empty region.
  EmptyTexelCost emptyTexelCost = EmptyTexelCost::kExtendOld;
  // Measured with these three defaults (bench synth --bands 5 --quick, 128²
  // exemplars, Planar16; seam ratio four-step / diamond): wrinkles 1.047 /
  // 1.127, holes 1.152 / 1.248, reactdiffuse 1.854 / 2.605, floortile 1.009 /
  // 1.019, specular 0.989 / 1.016. With overlap 0, kZero and one cut (the
  // paper's steps): 1.095, 1.391, 2.602, 1.031, 0.983.
  bool quiet = false;

  // Throws btf::Error naming the first bad option (h even, h < w, method, ...).
  void validate() const;
  // frameOverlap with −1 resolved.
  int resolvedFrameOverlap() const;
};

// Mean weighted norm ‖x(p) − x(q)‖ (exemplar.h metric) over all horizontal
// and vertical 4-neighbour pairs of the exemplar: the unit of the thresholds.
double exemplarSeamScale(const Exemplar& exemplar);

// Synthesizes every tile of options.set (tileCount(set, colours), by canonical
// id). `backend` computes candidate error maps (nullptr: the CPU reference).
// Progress per step on stderr unless options.quiet; wall-clock seconds per
// step in the result's times. Same exemplar, options and seed → identical
// sources. Throws btf::Error on invalid options or an exemplar too small for
// the tile and patch sizes.
SynthesizedTileSet synthesizeTiles(const RotatedExemplars& exemplar, const TileSynthesisOptions& options,
                                   ErrorMapBackend* backend = nullptr);

// The same honouring user constraints (synthesis_constraints.h; four-step
// method only, else btf::Error): pinned features, fixed corner samples.
// Empty constraints give exactly the overload above; otherwise the result is
// what a TileSynthesisSession (tile_synthesis_session.h) holds after any
// sequence of updates ending with these constraints.
SynthesizedTileSet synthesizeTiles(const RotatedExemplars& exemplar, const TileSynthesisOptions& options,
                                   const SynthesisConstraints& constraints, ErrorMapBackend* backend = nullptr);

// ---- The settings of each step, shared by both overloads and the session ----

// Corner sampling with the options' candidates, rounds and salted seed.
CornerSamplingOptions cornerSamplingOptions(const TileSynthesisOptions& options);
// The exemplar turns of options.patchTurns (1 → {0}, 2 → {0, 2}, 4 → all).
std::vector<int> patchTurnList(int patchTurns);
// The fill of the strip of `colour` (pass it alone to synthesizeEdges);
// `scale` = exemplarSeamScale.
EdgeSynthesisOptions edgeSynthesisOptions(const TileSynthesisOptions& options, double scale, int colour);
// The fill of tile `id`'s interior, avoid list empty, avoidRadius resolved
// (interiorAvoidRadius) for a set of `tiles` tiles.
FillOptions interiorFillOptions(const TileSynthesisOptions& options, const PatchSources& sources, double scale,
                                int id, int tiles);
// options.interiorAvoidRadius with −1 resolved: an equal share of the
// candidate origins per tile (a square of side 2r + 1), in [1, h/2].
int interiorAvoidRadius(const TileSynthesisOptions& options, const PatchSources& sources, int tiles);
// The constrained synthesis' diversity rule, a function of (seed, id) only:
// the candidate origins of every entry are covered by squares of `radius`
// (a grid of step 2r + 1), and tile `id` avoids each with probability 3/4
// (seeded by seed and id). Measured (holes 80², w 40, h 16, Planar16, the
// same strips): seam ratio 2.569 vs 2.560 for the earlier-tiles rule, 14 vs
// 16 distinct tile-centre sources of 16; avoiding half gave 2.449 but only 10.
// Empty when radius is 0.
std::vector<PatchPlacement> seededInteriorAvoid(const TileSynthesisOptions& options, const PatchSources& sources,
                                                int radius, int id);
// Throws btf::Error when the exemplar is too small for the options' tile,
// patch and edge sizes or too large for a TexelSource.
void checkExemplarFits(const Exemplar& exemplar, const TileSynthesisOptions& options);
// The result's description fields from the options and exemplar, tiles sized
// (tileCount) but empty, times 0.
SynthesizedTileSet tileSetShell(const RotatedExemplars& exemplar, const TileSynthesisOptions& options);
// A tile of the result from its interior fill (texels, mean seam error).
SynthesizedTile synthesizedTile(InteriorResult&& interior);

}  // namespace btf::engine
