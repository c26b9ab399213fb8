#pragma once
// User constraints of the four-step tile synthesis (paper §3.3, Fig. 7): the
// user pins features of the exemplar onto edge strips and tile interiors, and
// may fix the corner samples of an edge colour; synthesis fills the rest.
//
// Pinned texels. A placement copies the mask texels of its feature (feature
// box texel (bx, by) with mask 1 = exemplar texel (f.x + bx, f.y + by), no
// turn) verbatim to its box, and every graph-cut fill that covers them treats
// them as fixed content (graph_cut_fill.h mask 0): no cut passes through them.
// The box's other texels are not pinned, the fill blends around the feature.
//
//   Edge placement: strip texel (x + bx, y + by) of the strip of `colour`
//     (strip frame of tile_frame.h: s along the edge, t across it, the centre
//     line between the halves at t = h/2). A box straddling t = h/2 puts half
//     of the feature (t ≥ h/2, half A) on the '+' tile and the rest (half B)
//     on the '−' tile of every edge of that colour, so across the edge the
//     feature is complete in any valid tiling. Its mask texels must avoid the
//     corner samples (s < h/2 or s ≥ w − h/2).
//   Interior placement: tile texel (x + bx, y + by) of canonical tile `tile`
//     (tile frame, 0 turns); its mask texels must lie inside the frame
//     (h/2 ≤ x, y < w − h/2), the box inside the tile.
//
// Corner constraints fix both corner samples of a colour (corner_sampling.h);
// the coordinate descent moves only the others.
//
// JSON (docs/constraints.md): masks are arrays of rows, each a string of
// '0'/'1', top row (by = 0) first.
#include "engine/synth/corner_sampling.h"
#include "engine/synth/feature_mask.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace btf::engine {

struct TileSynthesisOptions;

struct FeaturePlacement {
  int feature = 0;  // index into SynthesisConstraints::features
  enum class Target { Edge, Interior } target = Target::Edge;
  int colour = 0;   // Edge: the edge colour whose strip carries the feature
  int tile = 0;     // Interior: canonical tile id
  int x = 0, y = 0; // box origin: strip coordinates (Edge) or tile coordinates (Interior), texels
  bool operator==(const FeaturePlacement&) const = default;
};

// CornerConstraint (fixed corner samples of one colour) is corner_sampling.h's.

struct SynthesisConstraints {
  std::vector<FeatureMask> features;
  std::vector<FeaturePlacement> placements;
  std::vector<CornerConstraint> corners;

  // No placements and no corner constraints (unplaced features do not count):
  // synthesis is then exactly the unconstrained synthesizeTiles.
  bool empty() const { return placements.empty() && corners.empty(); }

  nlohmann::json toJson() const;
  // Throws btf::Error naming `where` (a file name, "constraints") and the
  // element (features[2].mask[3], placements[0].target, ...) that is missing
  // or malformed. Does not check against a tile set: see validate().
  static SynthesisConstraints fromJson(const nlohmann::json& json, const std::string& where);
  // Reads a JSON file; btf::Error naming the file when it is missing,
  // truncated or not valid constraints.
  static SynthesisConstraints load(const std::filesystem::path& path);
  // Writes atomically (engine/util/atomic_file.h), pretty-printed.
  void save(const std::filesystem::path& path) const;

  // Throws btf::Error naming the feature/placement/corner index and the
  // problem: a feature box outside the exemplar or a mask of the wrong size;
  // a placement's feature, colour or tile out of range; a box outside its
  // strip or tile; mask texels on the corner samples (Edge) or on the frame
  // (Interior); two placements on the same strip or tile with overlapping
  // mask texels; a corner colour out of range, given twice, or a sample
  // outside the exemplar; any constraint with the diamond method.
  void validate(const TileSynthesisOptions& options, int exemplarWidth, int exemplarHeight) const;

  bool operator==(const SynthesisConstraints&) const = default;
};

}  // namespace btf::engine
