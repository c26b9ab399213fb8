#pragma once
// Wang BTF tile synthesis (paper §3.2): the four-step method — corner
// sampling (corner_sampling.h), edge synthesis (edge_strips.h), frame
// construction (tile_frame.h), interior synthesis (tile_interior.h) — or the
// diamond baseline of Cohen et al. 2003 (diamond_tiles.h), for the canonical
// tile arrangement of any topology (canonical_arrangement.h: Planar16 or
// Surface96). The result references exemplar texels and their quarter turns
// (tile_set.h); packing into a file is btftiles_file.h's job.
#include "engine/synth/graph_cut.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_set.h"

#include <cstdint>
#include <string>

namespace btf::engine {

class ErrorMapBackend;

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
  // the same strips all copy the same best-matching block.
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

}  // namespace btf::engine
