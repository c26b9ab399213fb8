// Constrained four-step synthesis with partial re-synthesis (paper §3.3 and
// §3.2's four steps): what each step of a strip or tile reads is recorded
// as the pinned texels it would receive, and a step is redone exactly when
// those (or the steps before it) change. See the header for the rules.
#include "engine/synth/tile_synthesis_session.h"

#include "engine/synth/tile_frame.h"
#include "engine/synth/tile_interior.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <algorithm>

namespace btf::engine {

namespace {

using Target = FeaturePlacement::Target;

// The pinned texel of feature box texel (bx, by): the exemplar texel, unturned.
TexelSource featureSource(const FeatureMask& f, int bx, int by) {
  return {static_cast<std::uint16_t>(f.x + bx), static_cast<std::uint16_t>(f.y + by), 0};
}

// The strip of `colour` before edge synthesis: corner samples and pinned
// texels filled, kNoSource elsewhere.
EdgeStrip pinnedPartialStrip(const EdgeStrip& corners, const SynthesisConstraints& c, int colour) {
  EdgeStrip strip = corners;
  for (const FeaturePlacement& p : c.placements) {
    if (p.target != Target::Edge || p.colour != colour) continue;
    const FeatureMask& f = c.features[static_cast<std::size_t>(p.feature)];
    for (int by = 0; by < f.height; ++by)
      for (int bx = 0; bx < f.width; ++bx)
        if (f.contains(bx, by))
          strip.texels[static_cast<std::size_t>(p.y + by) * strip.width + p.x + bx] = featureSource(f, bx, by);
  }
  return strip;
}

// The interior pins of tile `id` in the tile frame (w², kNoSource where free).
std::vector<TexelSource> interiorPins(const SynthesisConstraints& c, int id, int w) {
  std::vector<TexelSource> pins(static_cast<std::size_t>(w) * w, kNoSource);
  for (const FeaturePlacement& p : c.placements) {
    if (p.target != Target::Interior || p.tile != id) continue;
    const FeatureMask& f = c.features[static_cast<std::size_t>(p.feature)];
    for (int by = 0; by < f.height; ++by)
      for (int bx = 0; bx < f.width; ++bx)
        if (f.contains(bx, by)) pins[static_cast<std::size_t>(p.y + by) * w + p.x + bx] = featureSource(f, bx, by);
  }
  return pins;
}

// Whether strip texel (s, t) of a pinned partial strip is a pinned texel
// (filled between the corner samples).
bool stripPinned(const TileGeometry& g, const EdgeStrip& partial, int s, int t) {
  return s >= g.half() && s < g.tileSize - g.half() && !(partial.at(s, t) == kNoSource);
}

// Every pin of a tile: its interior pins plus the frame texels that show a
// pinned strip texel of one of its sides (with the frame's source, turned).
std::vector<TexelSource> tilePins(const TileGeometry& g, const TileSignature& signature,
                                  const std::vector<EdgeStrip>& partials, const TileFrame& frame,
                                  std::vector<TexelSource> pins) {
  const int w = g.tileSize;
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x)
      for (int side = 0; side < kTileSides; ++side) {
        const SideTexel stored = storedTexelOnSide(g, side, x, y);
        if (!stored.inside) continue;
        const SideSignature sig = signature.sides[static_cast<std::size_t>(side)];
        const StripTexel t = storedHalfTexel(g, sig.plus, stored.x, stored.y);
        if (stripPinned(g, partials[static_cast<std::size_t>(sig.colour)], t.s, t.t)) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          pins[i] = frame.texels[i];
        }
      }
  return pins;
}

bool sameStrip(const EdgeStrip& a, const EdgeStrip& b) { return a.texels == b.texels; }

}  // namespace

TileSynthesisSession::TileSynthesisSession(const RotatedExemplars& exemplars, TileSynthesisOptions options,
                                           ErrorMapBackend* backend)
    : exemplars_(&exemplars), options_(std::move(options)), backend_(backend) {
  options_.validate();
  if (options_.method != "four-step")
    fail("tile synthesis session: method '{}' takes no constraints (only four-step does)", options_.method);
  checkExemplarFits(exemplars.original(), options_);
  tiles_ = tileSetShell(exemplars, options_);
  tiles_.tiles.clear();
}

TileSynthesisSession::~TileSynthesisSession() = default;

const ResynthesisReport& TileSynthesisSession::update(const SynthesisConstraints& constraints) {
  const Stopwatch clock;
  constraints.validate(options_, exemplars_->original().width(), exemplars_->original().height());
  ResynthesisReport report;
  const int count = tileCount(options_.set, options_.colours);
  auto everything = [&] {
    for (int c = 0; c < options_.colours; ++c) report.strips.push_back(c);
    for (int id = 0; id < count; ++id) report.tiles.push_back(id);
  };
  if (constraints.empty()) {
    // The unconstrained synthesis (its interiors depend on earlier tiles).
    if (!synthesized_ || !constraints_.empty()) {
      tiles_ = synthesizeTiles(*exemplars_, options_, backend_);
      everything();
    }
    corners_.reset();
    strips_.clear();
    partials_.clear();
  } else if (!synthesized_ || constraints_.empty() || constraints.corners != constraints_.corners) {
    synthesizeAll(constraints);
    everything();
  } else {
    synthesizeChanges(constraints, report);
  }
  synthesized_ = true;
  constraints_ = constraints;
  report.seconds = clock.seconds();
  report_ = std::move(report);
  return report_;
}

void TileSynthesisSession::synthesizeAll(const SynthesisConstraints& constraints) {
  const TileGeometry g{options_.tileSize, options_.edgeHeight};
  const int count = tileCount(options_.set, options_.colours);
  if (!sources_) {
    scale_ = exemplarSeamScale(exemplars_->original());
    const std::vector<int> turns = patchTurnList(options_.patchTurns);
    sources_ = std::make_unique<PatchSources>(*exemplars_, turns, options_.searchRank);
  }
  tiles_ = tileSetShell(*exemplars_, options_);

  Progress cornerProgress("corners", 1, options_.quiet);
  corners_.emplace(*exemplars_, g, cornerSamplingOptions(options_), constraints.corners);
  cornerProgress.advance();
  cornerProgress.finish();
  tiles_.times.corners = cornerProgress.seconds();

  std::vector<int> colours(static_cast<std::size_t>(options_.colours)), ids(static_cast<std::size_t>(count));
  for (int c = 0; c < options_.colours; ++c) colours[static_cast<std::size_t>(c)] = c;
  for (int id = 0; id < count; ++id) ids[static_cast<std::size_t>(id)] = id;
  partials_.assign(static_cast<std::size_t>(options_.colours), EdgeStrip{});
  strips_.assign(static_cast<std::size_t>(options_.colours), EdgeStrip{});
  redoStrips(colours, constraints);
  redoTiles(ids, constraints);
}

void TileSynthesisSession::synthesizeChanges(const SynthesisConstraints& constraints, ResynthesisReport& report) {
  const int w = options_.tileSize, count = tileCount(options_.set, options_.colours);
  std::vector<std::uint8_t> stripChanged(static_cast<std::size_t>(options_.colours), 0);
  for (int c = 0; c < options_.colours; ++c) {
    const EdgeStrip partial =
        pinnedPartialStrip(corners_->partialStrips()[static_cast<std::size_t>(c)], constraints, c);
    if (!sameStrip(partial, partials_[static_cast<std::size_t>(c)])) {
      stripChanged[static_cast<std::size_t>(c)] = 1;
      report.strips.push_back(c);
    }
  }
  for (int id = 0; id < count; ++id) {
    const TileSignature signature = tileSignature(options_.set, id, options_.colours);
    bool changed = interiorPins(constraints, id, w) != interiorPins(constraints_, id, w);
    for (const SideSignature& side : signature.sides) changed = changed || stripChanged[static_cast<std::size_t>(side.colour)];
    if (changed) report.tiles.push_back(id);
  }
  tiles_.times = {};
  redoStrips(report.strips, constraints);
  redoTiles(report.tiles, constraints);
}

void TileSynthesisSession::redoStrips(const std::vector<int>& colours, const SynthesisConstraints& constraints) {
  const TileGeometry g{options_.tileSize, options_.edgeHeight};
  Progress progress("edges", colours.size(), options_.quiet);
  for (int c : colours) {
    const std::size_t k = static_cast<std::size_t>(c);
    partials_[k] = pinnedPartialStrip(corners_->partialStrips()[k], constraints, c);
    EdgeSynthesisResult r =
        synthesizeEdges(*exemplars_, *sources_, g, {partials_[k]}, edgeSynthesisOptions(options_, scale_, c), backend_);
    strips_[k] = std::move(r.strips.front());
    progress.advance();
  }
  progress.finish();
  tiles_.times.edges = progress.seconds();
}

void TileSynthesisSession::redoTiles(const std::vector<int>& ids, const SynthesisConstraints& constraints) {
  const TileGeometry g{options_.tileSize, options_.edgeHeight};
  const int count = tileCount(options_.set, options_.colours);
  const int overlap = options_.resolvedFrameOverlap();
  Progress progress("tiles", ids.size(), options_.quiet);
  double frameSeconds = 0;
  for (int id : ids) {
    const Stopwatch frameClock;
    const TileSignature signature = tileSignature(options_.set, id, options_.colours);
    const TileFrame frame = buildTileFrame(g, signature, strips_, *corners_);
    const std::vector<TexelSource> pins =
        tilePins(g, signature, partials_, frame, interiorPins(constraints, id, options_.tileSize));
    frameSeconds += frameClock.seconds();
    FillOptions fill = interiorFillOptions(options_, *sources_, scale_, id, count);
    fill.avoid = seededInteriorAvoid(options_, *sources_, fill.avoidRadius, id);
    tiles_.tiles[static_cast<std::size_t>(id)] =
        synthesizedTile(synthesizeInterior(*exemplars_, *sources_, g, frame, fill, overlap, backend_, pins));
    progress.advance();
  }
  progress.finish();
  tiles_.times.frames = frameSeconds;
  tiles_.times.interiors = progress.seconds() - frameSeconds;
}

}  // namespace btf::engine
