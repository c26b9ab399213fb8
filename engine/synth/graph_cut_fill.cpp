// The graph-cut filling loop of paper §3.2.2 (used again for the interior,
// §3.2.4), with patch placement and seam costs after Kwatra et al. 2003,
// "Graphcut Textures" (§3.1 entire patch matching, §3.2 seam refinement).
//
// Per-texel similarity errors E start at +∞ on the empty region. A candidate
// patch is cut against the canvas; the texels it affects are those that take
// the new patch and the old texels beside the new seam. Their errors after the
// cut are the seam errors of graph_cut.h (0 inside the patch; a new texel
// beside fixed content takes the fixed side's share of that seam), old texels
// keeping the larger of their old and new seam error; the patch is applied
// only when that sum is below the current sum over the same texels. With
// cutCandidates > 1, several patches are cut per step and the one with the
// largest decrease (while filling: the least seam error) is the proposal.
#include "engine/synth/graph_cut_fill.h"

#include "engine/synth/error_map_backend.h"
#include "engine/synth/graph_cut.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/tiling/canonical_arrangement.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

namespace btf::engine {

namespace {

constexpr double kEmpty = std::numeric_limits<double>::infinity();

struct Target {
  int x = -1, y = -1;
  bool refine = false;
};

// The next texel to cover: the first empty region texel in raster order, or,
// once full, the worst texel still worth trying (ties by index). x < 0: none.
Target pickTarget(const Canvas& canvas, std::span<const std::uint8_t> region, const std::vector<double>& error,
                  const std::vector<int>& attempts, int maxAttempts) {
  Target best;
  double worst = -1;
  for (int y = 0; y < canvas.height(); ++y)
    for (int x = 0; x < canvas.width(); ++x) {
      const std::size_t i = canvas.index(x, y);
      if (!region[i]) continue;
      if (!canvas.filled(x, y)) return {x, y, false};
      if (attempts[i] < maxAttempts && error[i] > worst) {
        worst = error[i];
        best = {x, y, true};
      }
    }
  return best;
}

// Window origin on one axis: the target sits a quarter (filling: overlap up
// and left, where raster order has already filled) or a half (refinement:
// centred) into the patch, moved by a seeded jitter of up to size/8 and
// clamped to the canvas. The window always contains the target.
int windowOrigin(int target, int size, int extent, bool refine, std::uint64_t random) {
  const int jitterRange = std::max(1, size / 8);
  const int jitter = static_cast<int>(random % static_cast<std::uint64_t>(jitterRange));
  const int origin = refine ? target - size / 2 + jitter - jitterRange / 2 : target - size / 4 - jitter;
  return std::clamp(origin, std::max(0, target - size + 1), std::min(extent - size, target));
}

struct Totals {
  double total = 0, max = 0;
};

Totals regionTotals(std::span<const std::uint8_t> region, const std::vector<double>& error) {
  Totals t;
  for (std::size_t i = 0; i < error.size(); ++i)
    if (region[i]) {
      t.total += error[i];
      t.max = std::max(t.max, error[i]);
    }
  return t;
}

// A candidate of one PatchSources entry.
struct SourcedCandidate {
  int entry = 0;
  Candidate candidate;
};

// Marks, per entry's map, the offsets within `radius` of an avoided placement.
// Returns false (and leaves no mark) when that would block every offset.
bool blockAvoided(const std::vector<ErrorMap>& maps, std::span<const PatchPlacement> avoid, int radius,
                  std::vector<std::vector<std::uint8_t>>& blocked) {
  blocked.resize(maps.size());
  std::size_t open = 0;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const ErrorMap& map = maps[m];
    blocked[m].assign(map.error.size(), 0);
    for (const PatchPlacement& p : avoid) {
      if (p.entry != static_cast<int>(m)) continue;
      for (int y = std::max(0, p.y - radius); y <= std::min(map.height - 1, p.y + radius); ++y)
        for (int x = std::max(0, p.x - radius); x <= std::min(map.width - 1, p.x + radius); ++x)
          blocked[m][static_cast<std::size_t>(y) * map.width + x] = 1;
    }
    open += static_cast<std::size_t>(std::count(blocked[m].begin(), blocked[m].end(), std::uint8_t{0}));
  }
  if (open > 0) return true;
  for (auto& b : blocked) std::fill(b.begin(), b.end(), std::uint8_t{0});
  return false;
}

// Kwatra-style randomised choice over the maps of every entry, as
// chooseCandidate() does for one map: uniform among all offsets within
// (1 + tolerance)·best + 1e-9 of the best error over all maps, in entry order
// then offset order. Offsets marked in `blocked` take no part.
SourcedCandidate chooseAmong(const std::vector<ErrorMap>& maps, const std::vector<std::vector<std::uint8_t>>& blocked,
                             double tolerance, std::uint64_t seed) {
  auto open = [&](std::size_t m, std::size_t i) { return blocked[m][i] == 0; };
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < maps.size(); ++m)
    for (std::size_t i = 0; i < maps[m].error.size(); ++i)
      if (open(m, i)) best = std::min(best, maps[m].error[i]);
  const double limit = best * (1.0 + tolerance) + 1e-9;
  std::size_t count = 0;
  for (std::size_t m = 0; m < maps.size(); ++m)
    for (std::size_t i = 0; i < maps[m].error.size(); ++i)
      if (open(m, i) && maps[m].error[i] <= limit) ++count;
  BTF_CHECK(count > 0);
  std::size_t pick = static_cast<std::size_t>(mixSeed(seed, 0) % count);
  for (std::size_t m = 0; m < maps.size(); ++m)
    for (std::size_t i = 0; i < maps[m].error.size(); ++i)
      if (open(m, i) && maps[m].error[i] <= limit && pick-- == 0) {
        const int index = static_cast<int>(i);
        return {static_cast<int>(m), {index % maps[m].width, index / maps[m].width, maps[m].error[i]}};
      }
  BTF_CHECK(false);
  return {};
}

// The `count` − 1 lowest-error open offsets over all maps besides those in
// `out` (which holds the random pick), each at least `spacing` texels
// (Chebyshev, same entry) from every offset already in `out`: distinct
// patches, not the best one shifted by a texel. Ties by entry, then index.
void appendBestCandidates(const std::vector<ErrorMap>& maps, const std::vector<std::vector<std::uint8_t>>& blocked,
                          int count, int spacing, std::vector<SourcedCandidate>& out) {
  if (count <= 1) return;
  struct Ranked {
    double error;
    int entry, index;
  };
  std::vector<Ranked> ranked;
  for (std::size_t m = 0; m < maps.size(); ++m)
    for (std::size_t i = 0; i < maps[m].error.size(); ++i)
      if (!blocked[m][i]) ranked.push_back({maps[m].error[i], static_cast<int>(m), static_cast<int>(i)});
  std::sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    return std::tie(a.error, a.entry, a.index) < std::tie(b.error, b.entry, b.index);
  });
  for (const Ranked& r : ranked) {
    if (static_cast<int>(out.size()) >= count) break;
    const ErrorMap& map = maps[static_cast<std::size_t>(r.entry)];
    const int x = r.index % map.width, y = r.index / map.width;
    bool near = false;
    for (const SourcedCandidate& c : out)
      near = near || (c.entry == r.entry && std::abs(c.candidate.x - x) < spacing && std::abs(c.candidate.y - y) < spacing);
    if (!near) out.push_back({r.entry, {x, y, r.error}});
  }
}

// One candidate patch cut against the window.
struct Proposal {
  SourcedCandidate sourced;
  SeamCut cut;
  std::vector<std::uint8_t> affected;  // window texels whose error changes
  std::vector<double> after;           // their errors after the cut
  std::vector<float> newValues;        // the patch (kept for the best proposal)
  double before = 0, proposed = 0;     // Σ errors of the affected texels
  // Lowers the errors more (by less seam error where they were empty).
  bool better(const Proposal& other) const {
    const bool fills = !std::isfinite(before), otherFills = !std::isfinite(other.before);
    if (fills != otherFills) return fills;
    return fills ? proposed < other.proposed : proposed - before < other.proposed - other.before;
  }
};

}  // namespace

PatchSources::PatchSources(const Exemplar& exemplar, int searchRank) {
  entries_.push_back(Entry{&exemplar, 0, SearchSpace(exemplar, searchRank)});
}

PatchSources::PatchSources(const RotatedExemplars& exemplars, std::span<const int> turns, int searchRank)
    : rotated_(&exemplars) {
  if (turns.empty()) fail("patch sources: at least one exemplar turn is required");
  for (std::size_t i = 0; i < turns.size(); ++i) {
    const int turn = wrapQuarterTurns(turns[i]);
    for (std::size_t j = 0; j < i; ++j)
      if (wrapQuarterTurns(turns[j]) == turn) fail("patch sources: exemplar turn {} is listed twice", turn);
    entries_.push_back(Entry{&exemplars.turned(turn), turn, SearchSpace(exemplars.turned(turn), searchRank)});
  }
}

TexelSource PatchSources::source(int entry, int x, int y) const {
  const Entry& e = entries_[static_cast<std::size_t>(entry)];
  if (!rotated_) return {static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 0};
  const auto [sx, sy] = rotated_->source(e.turn, x, y);
  return {static_cast<std::uint16_t>(sx), static_cast<std::uint16_t>(sy), static_cast<std::uint8_t>(e.turn)};
}

int PatchSources::minWidth() const {
  int w = exemplar(0).width();
  for (const Entry& e : entries_) w = std::min(w, e.exemplar->width());
  return w;
}

int PatchSources::minHeight() const {
  int h = exemplar(0).height();
  for (const Entry& e : entries_) h = std::min(h, e.exemplar->height());
  return h;
}

FillResult graphCutFill(const Exemplar& exemplar, Canvas& canvas, std::span<const std::uint8_t> region,
                        const FillOptions& options) {
  if (canvas.dims() != exemplar.dims())
    fail("graph-cut fill: canvas has {} coefficients, exemplar {}", canvas.dims(), exemplar.dims());
  return graphCutFill(PatchSources(exemplar, options.searchRank), canvas, region, options);
}

FillResult graphCutFill(const PatchSources& sources, Canvas& canvas, std::span<const std::uint8_t> region,
                        const FillOptions& options, ErrorMapBackend* backend) {
  const Stopwatch clock;
  CpuErrorMapBackend cpu;
  ErrorMapBackend& maps = backend ? *backend : cpu;
  const int fillWidth = options.patchWidth, fillHeight = options.patchHeight;
  const int refineWidth = options.refinePatchWidth > 0 ? options.refinePatchWidth : fillWidth;
  const int refineHeight = options.refinePatchHeight > 0 ? options.refinePatchHeight : fillHeight;
  const int width = canvas.width(), height = canvas.height(), dims = canvas.dims();
  if (dims != sources.dims()) fail("graph-cut fill: canvas has {} coefficients, exemplar {}", dims, sources.dims());
  if (region.size() != static_cast<std::size_t>(width) * height)
    fail("graph-cut fill: region mask has {} texels, canvas {}×{}", region.size(), width, height);
  for (const auto& [pw, ph] : {std::pair{fillWidth, fillHeight}, std::pair{refineWidth, refineHeight}})
    if (pw < 2 || ph < 2 || pw > sources.minWidth() || ph > sources.minHeight() || pw > width || ph > height)
      fail("graph-cut fill: patch {}×{} must be ≥ 2 and fit the {}×{} exemplar and the {}×{} canvas", pw, ph,
         sources.minWidth(), sources.minHeight(), width, height);
  if (options.maxIterations < 0 || options.maxRefineIterations < 0 || options.maxAttempts < 1 || options.tolerance < 0)
    fail("graph-cut fill: maxIterations ≥ 0, maxRefineIterations ≥ 0, maxAttempts ≥ 1 and tolerance ≥ 0 are required");
  if (!options.initialError.empty() && options.initialError.size() != region.size())
    fail("graph-cut fill: {} initial errors for a {}×{} canvas", options.initialError.size(), width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t mask = region[canvas.index(x, y)];
      if (mask > 2) fail("graph-cut fill: region mask value {} at ({}, {}) is not 0, 1 or 2", mask, x, y);
      if (mask == 1)
        canvas.clear(x, y);
      else if (!canvas.filled(x, y))
        fail("graph-cut fill: texel ({}, {}) is {} but has no content", x, y, mask ? "replaceable" : "outside the region");
    }

  if (options.coreRadius < 0) fail("graph-cut fill: coreRadius {} must be ≥ 0", options.coreRadius);
  if (options.cutCandidates < 1 || options.refineCutCandidates < 1 || options.cutCandidateSpacing < 1)
    fail("graph-cut fill: cutCandidates {}, refineCutCandidates {} and cutCandidateSpacing {} must be ≥ 1",
         options.cutCandidates, options.refineCutCandidates, options.cutCandidateSpacing);
  if (options.avoidRadius < 0) fail("graph-cut fill: avoidRadius {} must be ≥ 0", options.avoidRadius);
  const int coreRadius = options.coreRadius;
  const std::size_t texels = static_cast<std::size_t>(width) * height;
  FillResult result;
  std::vector<double>& error = result.texelError;
  error.assign(texels, 0.0);
  for (std::size_t i = 0; i < texels; ++i)
    if (region[i] == 1)
      error[i] = kEmpty;
    else if (region[i] == 2 && !options.initialError.empty())
      error[i] = options.initialError[i];
  std::vector<int> attempts(texels, 0);
  FillStats& stats = result.stats;

  // Window buffers, reused across iterations (resized to the window).
  std::vector<float> oldValues, newValues;
  std::vector<std::uint8_t> hasOld;
  std::vector<SeamConstraint> constraints;
  std::vector<double> keepOldCost;

  std::vector<ErrorMap> errorMaps(static_cast<std::size_t>(sources.count()));
  std::vector<std::vector<std::uint8_t>> blocked;
  int refinements = 0;
  for (; stats.iterations < options.maxIterations; ++stats.iterations) {
    const Target target = pickTarget(canvas, region, error, attempts, options.maxAttempts);
    if (target.x < 0) break;
    if (target.refine) {
      const Totals t = regionTotals(region, error);
      if (t.total <= options.maxTotalError && t.max <= options.maxTexelError) break;
      if (refinements++ >= options.maxRefineIterations) break;
    }
    const std::uint64_t random = mixSeed(options.seed, static_cast<std::uint64_t>(stats.iterations));
    const int pw = target.refine ? refineWidth : fillWidth, ph = target.refine ? refineHeight : fillHeight;
    const std::size_t windowTexels = static_cast<std::size_t>(pw) * ph;
    oldValues.resize(windowTexels * dims);
    newValues.resize(windowTexels * dims);
    hasOld.resize(windowTexels);
    constraints.resize(windowTexels);
    keepOldCost.resize(windowTexels);
    const PatchWindow window{windowOrigin(target.x, pw, width, target.refine, mixSeed(random, 1)),
                             windowOrigin(target.y, ph, height, target.refine, mixSeed(random, 2)), pw, ph};
    for (int e = 0; e < sources.count(); ++e)
      errorMaps[static_cast<std::size_t>(e)] = maps.errorMap(sources.space(e), canvas, window);
    blockAvoided(errorMaps, options.avoid, options.avoidRadius, blocked);
    // The window's old content and constraints do not depend on the patch.
    for (int j = 0; j < ph; ++j)
      for (int i = 0; i < pw; ++i) {
        const int cx = window.x + i, cy = window.y + j;
        const std::size_t w = static_cast<std::size_t>(j) * pw + i, c = canvas.index(cx, cy);
        std::copy_n(canvas.texel(cx, cy), dims, oldValues.data() + w * dims);
        hasOld[w] = canvas.filled(cx, cy) ? 1 : 0;
        keepOldCost[w] = target.refine && region[c] ? error[c] : 0.0;
        SeamConstraint constraint = SeamConstraint::kFree;
        if (!region[c]) {
          constraint = SeamConstraint::kKeepOld;  // fixed content
        } else if (target.refine && std::abs(cx - target.x) <= coreRadius && std::abs(cy - target.y) <= coreRadius) {
          constraint = SeamConstraint::kTakeNew;
        } else if (hasOld[w]) {
          // A new texel beside filled content outside the window would form a
          // seam the cut cannot price (B is unknown there): keep it old.
          const bool besideOutside = (i == 0 && cx > 0 && canvas.filled(cx - 1, cy)) ||
                                     (i == pw - 1 && cx + 1 < width && canvas.filled(cx + 1, cy)) ||
                                     (j == 0 && cy > 0 && canvas.filled(cx, cy - 1)) ||
                                     (j == ph - 1 && cy + 1 < height && canvas.filled(cx, cy + 1));
          if (besideOutside) constraint = SeamConstraint::kKeepOld;
        }
        constraints[w] = constraint;
      }

    // The Kwatra-style random pick, then (cutCandidates > 1) the next best
    // distinct offsets; each is cut, and the one that lowers the errors most
    // (fills with the least seam error) is the proposal.
    std::vector<SourcedCandidate> candidates = {
        chooseAmong(errorMaps, blocked, options.tolerance, mixSeed(random, 3))};
    appendBestCandidates(errorMaps, blocked, target.refine ? options.refineCutCandidates : options.cutCandidates,
                         options.cutCandidateSpacing, candidates);
    Proposal best, trial;
    for (const SourcedCandidate& sourced : candidates) {
      const Exemplar& exemplar = sources.exemplar(sourced.entry);
      for (int j = 0; j < ph; ++j)
        for (int i = 0; i < pw; ++i)
          std::copy_n(exemplar.texel(sourced.candidate.x + i, sourced.candidate.y + j), dims,
                      newValues.data() + (static_cast<std::size_t>(j) * pw + i) * dims);
      trial.sourced = sourced;
      trial.cut = cutSeam({pw, ph, dims, oldValues, hasOld, newValues, exemplar.weights(), constraints,
                           target.refine ? std::span<const double>(keepOldCost) : std::span<const double>()},
                          options.emptyCost);
      const SeamCut& cut = trial.cut;
      // Affected texels and their errors after the cut.
      // A new texel cut against fixed content (a frame, corner samples) has no
      // old content of its own, so the seam's cost M sits on the fixed side;
      // the new texel carries it instead, or refinement would never see seams
      // against the fixed content.
      auto fixedSeamShare = [&](int i, int j) {
        double share = 0;
        auto take = [&](int ni, int nj) {
          if (ni < 0 || nj < 0 || ni >= pw || nj >= ph) return;
          const std::size_t n = static_cast<std::size_t>(nj) * pw + ni;
          if (!cut.takesNew[n] && !region[canvas.index(window.x + ni, window.y + nj)])
            share = std::max(share, static_cast<double>(cut.seamError[n]));
        };
        take(i - 1, j);
        take(i + 1, j);
        take(i, j - 1);
        take(i, j + 1);
        return share;
      };
      trial.before = trial.proposed = 0;
      trial.affected.assign(windowTexels, 0);
      trial.after.assign(windowTexels, 0.0);
      for (int j = 0; j < ph; ++j)
        for (int i = 0; i < pw; ++i) {
          const std::size_t w = static_cast<std::size_t>(j) * pw + i;
          const bool isNew = cut.takesNew[w] != 0;
          const bool onSeam = (i > 0 && cut.takesNew[w - 1] != cut.takesNew[w]) ||
                              (i + 1 < pw && cut.takesNew[w + 1] != cut.takesNew[w]) ||
                              (j > 0 && cut.takesNew[w - pw] != cut.takesNew[w]) ||
                              (j + 1 < ph && cut.takesNew[w + pw] != cut.takesNew[w]);
          const std::size_t c = canvas.index(window.x + i, window.y + j);
          trial.affected[w] = (isNew || onSeam) && region[c] ? 1 : 0;
          if (!trial.affected[w]) continue;
          trial.after[w] = isNew ? std::max(static_cast<double>(cut.seamError[w]), fixedSeamShare(i, j))
                                 : std::max(error[c], static_cast<double>(cut.seamError[w]));
          trial.before += error[c];
          trial.proposed += trial.after[w];
        }
      if (best.cut.takesNew.empty() || trial.better(best)) {
        std::swap(best, trial);
        std::swap(best.newValues, newValues);  // the patch goes with its proposal
        newValues.resize(windowTexels * dims);
      }
    }
    if (!(best.proposed < best.before)) {
      ++stats.patchesRejected;
      ++attempts[canvas.index(target.x, target.y)];
      continue;
    }
    ++stats.patchesApplied;
    const Candidate& chosen = best.sourced.candidate;
    result.placements.push_back({best.sourced.entry, chosen.x, chosen.y});
    for (int j = 0; j < ph; ++j)
      for (int i = 0; i < pw; ++i) {
        const std::size_t w = static_cast<std::size_t>(j) * pw + i;
        if (!best.affected[w]) continue;
        const int cx = window.x + i, cy = window.y + j;
        if (best.cut.takesNew[w])
          canvas.set(cx, cy, best.newValues.data() + w * dims,
                     sources.source(best.sourced.entry, chosen.x + i, chosen.y + j));
        error[canvas.index(cx, cy)] = best.after[w];
      }
  }

  const Totals t = regionTotals(region, error);
  stats.totalError = t.total;
  stats.maxTexelError = t.max;
  stats.filled = std::isfinite(t.max);
  stats.converged = stats.filled && t.total <= options.maxTotalError && t.max <= options.maxTexelError;
  stats.seconds = clock.seconds();
  return result;
}

}  // namespace btf::engine
