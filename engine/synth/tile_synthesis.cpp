// Wang BTF tile synthesis (paper §3.2, Table 3 for the per-step times): the
// four steps in order, or the diamond baseline of Cohen et al. 2003. Every
// random choice derives from options.seed through mixSeed with a fixed salt
// per step, colour and tile, so a tile's content does not depend on how many
// tiles or colours were synthesized before it.
#include "engine/synth/tile_synthesis.h"

#include "engine/synth/corner_sampling.h"
#include "engine/synth/diamond_tiles.h"
#include "engine/synth/edge_strips.h"
#include "engine/synth/graph_cut_fill.h"
#include "engine/synth/patch_search.h"
#include "engine/synth/tile_frame.h"
#include "engine/synth/tile_interior.h"
#include "engine/synth/tile_synthesis_session.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace btf::engine {

namespace {

// Salts of the random streams, one per step.
constexpr std::uint64_t kCornerSalt = 1, kEdgeSalt = 2, kInteriorSalt = 3, kDiamondSalt = 4, kDiversitySalt = 5;

// Minimum distance (texels, Chebyshev) between the offsets an interior fill
// step cuts, so that they are different patches, not one shifted by a texel.
constexpr int kCutCandidateSpacing = 4;

// Fill options for a region of `texels` texels, thresholds in absolute units.
FillOptions fillOptions(const TileSynthesisOptions& o, double scale, int regionTexels, int patchWidth,
                        int patchHeight, std::uint64_t seed) {
  FillOptions f;
  f.patchWidth = patchWidth;
  f.patchHeight = patchHeight;
  f.maxTexelError = o.maxTexelError * scale;
  f.maxTotalError = o.maxTotalError * scale * regionTexels;
  // Filling covers at least one texel per patch, so this bound never stops it.
  f.maxIterations = regionTexels + o.refinePatches;
  f.maxRefineIterations = o.refinePatches;
  f.seed = seed;
  f.tolerance = o.tolerance;
  return f;
}

double meanOf(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? 0 : sum / static_cast<double>(values.size());
}

void fourStep(const RotatedExemplars& exemplars, const TileSynthesisOptions& o, ErrorMapBackend* backend,
              SynthesizedTileSet& result) {
  const TileGeometry g{o.tileSize, o.edgeHeight};
  const double scale = exemplarSeamScale(exemplars.original());
  const int count = tileCount(o.set, o.colours);

  Progress cornerProgress("corners", 1, o.quiet);
  const CornerSampling corners(exemplars, g, cornerSamplingOptions(o));
  cornerProgress.advance();
  cornerProgress.finish();
  result.times.corners = cornerProgress.seconds();

  Progress edgeProgress("edges", static_cast<std::uint64_t>(o.colours) + 1, o.quiet);
  // The search spaces (a PCA per turn) are built once for edges and interiors.
  const std::vector<int> turns = patchTurnList(o.patchTurns);
  const PatchSources sources(exemplars, turns, o.searchRank);
  edgeProgress.advance();
  std::vector<EdgeStrip> strips;
  for (int c = 0; c < o.colours; ++c) {
    // One strip at a time for progress.
    EdgeSynthesisResult r = synthesizeEdges(exemplars, sources, g, {corners.partialStrips()[static_cast<std::size_t>(c)]},
                                            edgeSynthesisOptions(o, scale, c), backend);
    strips.push_back(std::move(r.strips.front()));
    edgeProgress.advance();
  }
  edgeProgress.finish();
  result.times.edges = edgeProgress.seconds();

  Progress frameProgress("frames", static_cast<std::uint64_t>(count), o.quiet);
  std::vector<TileFrame> frames;
  frames.reserve(static_cast<std::size_t>(count));
  for (int id = 0; id < count; ++id) {
    frames.push_back(buildTileFrame(g, tileSignature(o.set, id, o.colours), strips, corners));
    frameProgress.advance();
  }
  frameProgress.finish();
  result.times.frames = frameProgress.seconds();

  Progress interiorProgress("interiors", static_cast<std::uint64_t>(count), o.quiet);
  const int overlap = o.resolvedFrameOverlap();
  std::vector<PatchPlacement> used;  // the first interior patch of every earlier tile
  for (int id = 0; id < count; ++id) {
    FillOptions fill = interiorFillOptions(o, sources, scale, id, count);
    fill.avoid = used;
    InteriorResult r =
        synthesizeInterior(exemplars, sources, g, frames[static_cast<std::size_t>(id)], fill, overlap, backend);
    if (!r.placements.empty()) used.push_back(r.placements.front());
    result.tiles[static_cast<std::size_t>(id)] = synthesizedTile(std::move(r));
    interiorProgress.advance();
  }
  interiorProgress.finish();
  result.times.interiors = interiorProgress.seconds();
}

}  // namespace

void TileSynthesisOptions::validate() const {
  TileGeometry{tileSize, edgeHeight}.validate();
  tileCount(set, colours);  // throws for a colour count out of range
  if (method != "four-step" && method != "diamond")
    fail("tile synthesis: method '{}' is unknown (four-step or diamond)", method);
  if (searchRank < 0) fail("tile synthesis: search rank {} must be ≥ 0 (0 = full space)", searchRank);
  if (!(maxTexelError >= 0) || !(maxTotalError >= 0))
    fail("tile synthesis: error thresholds ({}, {}) must be ≥ 0", maxTexelError, maxTotalError);
  if (patchSize < 2) fail("tile synthesis: patch size {} must be at least 2", patchSize);
  if (refinePatchSize != 0 && refinePatchSize < 2)
    fail("tile synthesis: refine patch size {} must be 0 (the patch size) or at least 2", refinePatchSize);
  if (refinePatches < 0) fail("tile synthesis: refine patches {} must be ≥ 0", refinePatches);
  if (cornerCandidates < 1 || cornerRounds < 0)
    fail("tile synthesis: corner candidates ({}) must be ≥ 1 and rounds ({}) ≥ 0", cornerCandidates, cornerRounds);
  if (patchTurns != 1 && patchTurns != 2 && patchTurns != 4)
    fail("tile synthesis: patch turns {} must be 1, 2 or 4", patchTurns);
  if (interiorAvoidRadius < -1) fail("tile synthesis: interior avoid radius {} must be ≥ −1", interiorAvoidRadius);
  if (!(tolerance >= 0)) fail("tile synthesis: tolerance {} must be ≥ 0", tolerance);
  if (interiorCutCandidates < 1 || edgeCutCandidates < 1)
    fail("tile synthesis: cut candidates (interior {}, edges {}) must be at least 1", interiorCutCandidates,
         edgeCutCandidates);
  if (frameOverlap < -1 || frameOverlap >= edgeHeight / 2)
    fail("tile synthesis: frame overlap {} must be −1 (automatic) or in [0, h/2 = {})", frameOverlap, edgeHeight / 2);
}

int TileSynthesisOptions::resolvedFrameOverlap() const {
  return frameOverlap >= 0 ? frameOverlap : std::max(0, edgeHeight / 2 - 1);
}

double exemplarSeamScale(const Exemplar& exemplar) {
  double sum = 0;
  long pairs = 0;
  for (int y = 0; y < exemplar.height(); ++y)
    for (int x = 0; x < exemplar.width(); ++x) {
      if (x + 1 < exemplar.width()) {
        sum += std::sqrt(exemplar.distance(exemplar.texel(x, y), exemplar.texel(x + 1, y)));
        ++pairs;
      }
      if (y + 1 < exemplar.height()) {
        sum += std::sqrt(exemplar.distance(exemplar.texel(x, y), exemplar.texel(x, y + 1)));
        ++pairs;
      }
    }
  return pairs > 0 ? sum / static_cast<double>(pairs) : 0.0;
}

CornerSamplingOptions cornerSamplingOptions(const TileSynthesisOptions& o) {
  return {o.colours, o.cornerCandidates, o.cornerRounds, mixSeed(o.seed, kCornerSalt)};
}

std::vector<int> patchTurnList(int patchTurns) {
  if (patchTurns == 1) return {0};
  if (patchTurns == 2) return {0, 2};
  return {0, 1, 2, 3};
}

EdgeSynthesisOptions edgeSynthesisOptions(const TileSynthesisOptions& o, double scale, int colour) {
  const int w = o.tileSize, h = o.edgeHeight;
  EdgeSynthesisOptions edge;
  edge.fill = fillOptions(o, scale, (w - h) * h, o.patchSize, h, mixSeed(o.seed, kEdgeSalt));
  edge.fill.emptyCost = o.emptyTexelCost;
  edge.fill.cutCandidates = o.edgeCutCandidates;
  edge.fill.cutCandidateSpacing = kCutCandidateSpacing;
  // synthesizeEdges mixes in the strip's index within its call again.
  edge.fill.seed = mixSeed(edge.fill.seed, static_cast<std::uint64_t>(colour));
  return edge;
}

int interiorAvoidRadius(const TileSynthesisOptions& o, const PatchSources& sources, int tiles) {
  if (o.interiorAvoidRadius >= 0) return o.interiorAvoidRadius;
  const int patch = std::min(o.patchSize, o.tileSize), h = o.edgeHeight;
  double offsets = 0;
  for (int e = 0; e < sources.count(); ++e)
    offsets += static_cast<double>(sources.exemplar(e).width() - patch + 1) * (sources.exemplar(e).height() - patch + 1);
  const int share = static_cast<int>(std::floor((std::sqrt(offsets / std::max(1, tiles)) - 1) / 2));
  return std::clamp(share, 1, std::max(1, h / 2));
}

FillOptions interiorFillOptions(const TileSynthesisOptions& o, const PatchSources& sources, double scale, int id,
                                int tiles) {
  const int interior = (o.tileSize - o.edgeHeight) * (o.tileSize - o.edgeHeight);
  FillOptions fill = fillOptions(o, scale, interior, o.patchSize, o.patchSize,
                                 mixSeed(mixSeed(o.seed, kInteriorSalt), static_cast<std::uint64_t>(id)));
  fill.refinePatchWidth = fill.refinePatchHeight = o.refinePatchSize;
  fill.emptyCost = o.emptyTexelCost;
  fill.cutCandidates = o.interiorCutCandidates;
  fill.cutCandidateSpacing = kCutCandidateSpacing;
  fill.avoidRadius = interiorAvoidRadius(o, sources, tiles);
  return fill;
}

std::vector<PatchPlacement> seededInteriorAvoid(const TileSynthesisOptions& o, const PatchSources& sources, int radius,
                                                int id) {
  std::vector<PatchPlacement> avoid;
  if (radius <= 0) return avoid;
  const int patch = std::min(o.patchSize, o.tileSize), step = 2 * radius + 1;
  const std::uint64_t seed = mixSeed(mixSeed(o.seed, kDiversitySalt), static_cast<std::uint64_t>(id));
  std::uint64_t square = 0;
  for (int e = 0; e < sources.count(); ++e) {
    const int xs = sources.exemplar(e).width() - patch + 1, ys = sources.exemplar(e).height() - patch + 1;
    for (int y = radius; y - radius < ys; y += step)
      for (int x = radius; x - radius < xs; x += step)
        if (mixSeed(seed, square++) % 4 != 0) avoid.push_back({e, x, y});
  }
  return avoid;
}

SynthesizedTile synthesizedTile(InteriorResult&& interior) {
  SynthesizedTile tile;
  tile.texels = std::move(interior.texels);
  tile.meanSeamError = meanOf(interior.texelError);
  return tile;
}

void checkExemplarFits(const Exemplar& e, const TileSynthesisOptions& options) {
  const bool diamond = options.method == "diamond";
  const int need = diamond ? options.tileSize : std::min(options.patchSize, options.tileSize);
  if (e.width() < need || e.height() < need || e.width() < options.edgeHeight || e.height() < options.edgeHeight)
    fail("tile synthesis: the {}×{} exemplar is too small for {} (needs at least {}×{} texels)", e.width(), e.height(),
         diamond ? "diamond samples of the tile size" : "the patch size", std::max(need, options.edgeHeight),
         std::max(need, options.edgeHeight));
  if (e.width() > 65535 || e.height() > 65535)
    fail("tile synthesis: the {}×{} exemplar exceeds the 65535 texels a source can address", e.width(), e.height());
}

SynthesizedTileSet tileSetShell(const RotatedExemplars& exemplar, const TileSynthesisOptions& options) {
  const Exemplar& e = exemplar.original();
  SynthesizedTileSet result;
  result.set = options.set;
  result.colours = options.colours;
  result.tileSize = options.tileSize;
  result.edgeHeight = options.edgeHeight;  // the diamond baseline does not use it
  result.method = options.method;
  result.seed = options.seed;
  result.exemplarWidth = e.width();
  result.exemplarHeight = e.height();
  result.lightBands = exemplar.lightBands();
  result.viewBands = exemplar.viewBands();
  result.tiles.resize(static_cast<std::size_t>(tileCount(options.set, options.colours)));
  return result;
}

SynthesizedTileSet synthesizeTiles(const RotatedExemplars& exemplar, const TileSynthesisOptions& options,
                                   ErrorMapBackend* backend) {
  options.validate();
  checkExemplarFits(exemplar.original(), options);
  SynthesizedTileSet result = tileSetShell(exemplar, options);
  if (options.method == "diamond") {
    DiamondOptions d;
    d.colours = options.colours;
    d.seed = mixSeed(options.seed, kDiamondSalt);
    d.margin = std::max(1, options.edgeHeight / 2);
    d.quiet = options.quiet;
    synthesizeDiamondTiles(exemplar, options.set, options.tileSize, d, result);
  } else {
    fourStep(exemplar, options, backend, result);
  }
  return result;
}

SynthesizedTileSet synthesizeTiles(const RotatedExemplars& exemplar, const TileSynthesisOptions& options,
                                   const SynthesisConstraints& constraints, ErrorMapBackend* backend) {
  if (constraints.empty()) {
    // Checked as the session would, so an error does not depend on emptiness.
    options.validate();
    constraints.validate(options, exemplar.original().width(), exemplar.original().height());
    return synthesizeTiles(exemplar, options, backend);
  }
  TileSynthesisSession session(exemplar, options, backend);
  session.update(constraints);
  return session.tiles();
}

}  // namespace btf::engine
