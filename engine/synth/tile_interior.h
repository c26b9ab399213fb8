#pragma once
// Step 4 of the four-step tile synthesis: interior synthesis (paper §3.2.4).
// The (w − h)² texels inside a tile's frame (tile_frame.h) are filled by the
// same graph-cut synthesis as the edges (graph_cut_fill.h), constrained by
// the frame. With overlap 0 (the paper) every frame texel is fixed content
// that patches must meet but never change, so the seam between frame and
// interior is forced onto the frame's inner border, one straight cut against
// whatever the patch holds there — measured on the synthetic presets, that
// ring held 89–96 % of the pairs above the tiling's 99th percentile on holes
// and reactdiffuse. With overlap k > 0, the inner k rows of each side's half
// (texels at distance ≥ h/2 − k from the tile border) are replaceable
// (graph_cut_fill.h mask 2): they keep the frame's content unless the cut
// hands them the patch, so the seam finds its own path through the band.
// The outer h/2 − k rows stay fixed, which keeps every pair across a tile
// edge a pair of its strip (edge synthesis) and the set a valid Wang set.
#include "engine/synth/graph_cut_fill.h"
#include "engine/synth/tile_frame.h"

#include <span>

namespace btf::engine {

class ErrorMapBackend;

struct InteriorResult {
  std::vector<TexelSource> texels;  // w², row-major, every texel valid
  std::vector<double> texelError;   // w²: interior similarity error, frame corner seam errors
  FillStats stats;
  std::vector<PatchPlacement> placements;  // applied patches, in order (graph_cut_fill.h)
};

// Fills the interior of `frame` with `fill` (patch size clamped to the tile;
// fill.initialError is set here), the inner `overlap` rows of the frame band
// replaceable (0 ≤ overlap < h/2, else btf::Error). `pinned` (empty, or w²
// sources with kNoSource where free) holds texels that stay verbatim and that
// no cut passes through (synthesis_constraints.h): inside the frame they are
// written first, on the frame they must equal the frame's texel (else
// btf::Error). Throws btf::Error when the fill does not complete within
// fill.maxIterations.
InteriorResult synthesizeInterior(const RotatedExemplars& exemplars, const PatchSources& sources,
                                  const TileGeometry& geometry, const TileFrame& frame, const FillOptions& fill,
                                  int overlap = 0, ErrorMapBackend* backend = nullptr,
                                  std::span<const TexelSource> pinned = {});

// The fill mask of a tile's interior synthesis: 1 inside the frame, 2 on the
// inner `overlap` rows of the band, 0 on the rest of the frame and on the
// pinned texels (as above; empty = none).
std::vector<std::uint8_t> interiorRegion(const TileGeometry& geometry, const TileFrame& frame, int overlap,
                                         std::span<const TexelSource> pinned = {});

}  // namespace btf::engine
