#pragma once
// Constrained four-step tile synthesis with partial re-synthesis (paper §3.3:
// the user drags features onto edges and interiors and sees the affected
// tiles re-synthesized). A session keeps every intermediate of the four steps
// (corner samples, strips, frames, tiles) and, on each update, redoes only
// what the change of constraints (synthesis_constraints.h) affects:
//
//   corner constraints or the switch between empty and non-empty constraints
//     → everything;
//   the edge placements of colour c (or a feature they use) → strip c and the
//     tiles with colour c on a side;
//   the interior placements of tile t (or a feature they use) → tile t.
//
// This is exact, not an approximation: with non-empty constraints every strip
// depends only on (seed, colour, its placements) and every tile only on
// (seed, id, its frame, its placements) — interior diversity then uses a
// per-tile rule (tile_synthesis.h, interiorAvoidRadius) instead of avoiding
// earlier tiles — so after any sequence of updates tiles() equals, byte for
// byte, a fresh synthesizeTiles(exemplars, options, constraints) with the last
// constraints (tested). Empty constraints give the unconstrained synthesis.
#include "engine/synth/corner_sampling.h"
#include "engine/synth/synthesis_constraints.h"
#include "engine/synth/tile_synthesis.h"

#include <memory>
#include <optional>
#include <vector>

namespace btf::engine {

struct ResynthesisReport {
  std::vector<int> strips;  // colours re-synthesized, ascending
  std::vector<int> tiles;   // canonical ids re-synthesized, ascending
  double seconds = 0;       // wall clock of the update
};

class TileSynthesisSession {
public:
  // `exemplars` and `backend` must outlive the session. Throws btf::Error on
  // invalid options (method "diamond" is refused: only the four-step method
  // takes constraints) or an exemplar too small for them. Synthesizes nothing
  // until the first update().
  TileSynthesisSession(const RotatedExemplars& exemplars, TileSynthesisOptions options,
                       ErrorMapBackend* backend = nullptr);
  ~TileSynthesisSession();
  TileSynthesisSession(const TileSynthesisSession&) = delete;
  TileSynthesisSession& operator=(const TileSynthesisSession&) = delete;

  // Validates `constraints` (btf::Error, the session unchanged) and
  // synthesizes what changed since the previous update (everything on the
  // first call). The report lives until the next update.
  const ResynthesisReport& update(const SynthesisConstraints& constraints);

  // The tile set after the last update (no tiles before the first); its
  // times are those of the last update's steps.
  const SynthesizedTileSet& tiles() const { return tiles_; }
  const SynthesisConstraints& constraints() const { return constraints_; }
  const TileSynthesisOptions& options() const { return options_; }

private:
  void synthesizeAll(const SynthesisConstraints& constraints);
  void synthesizeChanges(const SynthesisConstraints& constraints, ResynthesisReport& report);
  void redoStrips(const std::vector<int>& colours, const SynthesisConstraints& constraints);
  void redoTiles(const std::vector<int>& ids, const SynthesisConstraints& constraints);

  const RotatedExemplars* exemplars_;
  TileSynthesisOptions options_;
  ErrorMapBackend* backend_;
  double scale_ = 0;                       // exemplarSeamScale, with sources_
  std::unique_ptr<PatchSources> sources_;  // built on the first constrained update
  // With non-empty constraints: the corner samples, the strips before edge
  // synthesis (corner samples and pins) and after it, by colour.
  std::optional<CornerSampling> corners_;
  std::vector<EdgeStrip> partials_, strips_;
  bool synthesized_ = false;
  SynthesisConstraints constraints_;
  SynthesizedTileSet tiles_;
  ResynthesisReport report_;
};

}  // namespace btf::engine
