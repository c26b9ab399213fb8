#pragma once
// Step 2 of the four-step tile synthesis: edge synthesis (paper §3.2.2). The
// (w − h) × h texels of each colour's strip between its two corner samples
// (corner_sampling.h) are filled by graph-cut synthesis (graph_cut_fill.h):
// patches as tall as the strip, per-texel similarity errors tracked, a patch
// applied only where it lowers them, refinement until the thresholds or the
// iteration cap. The corner samples stay fixed, so the quarters that corner
// sampling joined are exactly the strip's ends.
#include "engine/synth/graph_cut_fill.h"
#include "engine/synth/tile_frame.h"

#include <vector>

namespace btf::engine {

class ErrorMapBackend;

// Options of every strip's fill. fill.patchHeight is ignored (the strip's
// height h is used); fill.patchWidth is clamped to the strip width; the seed
// of colour c is mixSeed(fill.seed, c).
struct EdgeSynthesisOptions {
  FillOptions fill;
};

struct EdgeSynthesisResult {
  std::vector<EdgeStrip> strips;  // complete, by colour
  std::vector<FillStats> stats;   // by colour
};

// Completes each partial strip (w × h, corner samples filled, kNoSource
// between except for pinned texels: synthesis_constraints.h features, kept
// verbatim as fixed content that no cut passes through, error 0). Throws
// btf::Error when a strip is not such a partial strip or the fill options are
// invalid. Deterministic for the seed.
EdgeSynthesisResult synthesizeEdges(const RotatedExemplars& exemplars, const PatchSources& sources,
                                    const TileGeometry& geometry, const std::vector<EdgeStrip>& partialStrips,
                                    const EdgeSynthesisOptions& options, ErrorMapBackend* backend = nullptr);

}  // namespace btf::engine
