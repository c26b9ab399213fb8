// The model behind `btftile edit` (issue #7 parts 4 and 5; paper §3.3, Fig.
// 7): document actions, partial re-synthesis, renderings. See edit_model.h.
#include "apps/btftile/edit_model.h"

#include "engine/edit/colour_tuning.h"
#include "engine/edit/segmentation.h"
#include "engine/sh/rotation.h"
#include "engine/synth/btftiles_file.h"
#include "engine/synth/exemplar.h"
#include "engine/util/error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace btf::app {
namespace {

// Continuous point (x, y) of a tile side k's band turned back to the frame in
// which the stored strip half lies on the south side: R_{−k}((x, y) − c) + c,
// c the tile centre (canonical_arrangement.h: a half on side k is turned by k).
std::array<double, 2> toSouthFrame(int side, double x, double y, int w) {
  const double c = w / 2.0, dx = x - c, dy = y - c;
  switch (engine::wrapQuarterTurns(side)) {
    case 0: return {x, y};
    case 1: return {c + dy, c - dx};
    case 2: return {c - dx, c - dy};
    default: return {c - dy, c + dx};
  }
}

int clampOrigin(int origin, int lo, int hi) { return hi < lo ? origin : std::clamp(origin, lo, hi); }

}  // namespace

Eigen::Vector3d directionFromAngles(double thetaDegrees, double phiDegrees) {
  const double t = thetaDegrees * std::numbers::pi / 180, p = phiDegrees * std::numbers::pi / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

EditModel::EditModel(engine::ShBtf shbtf, EditModelOptions options, engine::SynthesisConstraints initial)
    : shbtf_(std::move(shbtf)), options_(std::move(options)) {
  options_.synthesis.validate();
  const engine::ShBtfShape& shape = shbtf_.shape();
  exemplars_ = std::make_unique<engine::RotatedExemplars>(engine::Exemplar::fromShBtf(shbtf_), shape.lightBands,
                                                          shape.viewBands);
  initial.validate(options_.synthesis, shape.width, shape.height);
  session_ = std::make_unique<engine::TileSynthesisSession>(*exemplars_, options_.synthesis);
  document_ = EditDocument(EditSnapshot{std::move(initial), {}});
  renderViews();
  syncSession();
}

EditModel::~EditModel() = default;

void EditModel::setLight(double thetaDegrees, double phiDegrees) {
  light_ = {std::clamp(thetaDegrees, 0.0, 90.0), phiDegrees};
  renderViews();
}

void EditModel::setView(double thetaDegrees, double phiDegrees) {
  view_ = {std::clamp(thetaDegrees, 0.0, 90.0), phiDegrees};
  renderViews();
}

void EditModel::renderViews() {
  const Eigen::Vector3d l = directionFromAngles(light_[0], light_[1]);
  const Eigen::Vector3d v = directionFromAngles(view_[0], view_[1]);
  for (int q = 0; q < 4; ++q) {
    // A texel turned by q shows the BTF in a frame turned by q: the unturned
    // texel under the directions turned by −q (as tile_preview.cpp shades).
    const Eigen::Matrix3d back = engine::rotationZ(-q * std::numbers::pi / 2);
    baseViews_[static_cast<std::size_t>(q)] = engine::renderExemplar(shbtf_, back * l, back * v);
  }
  applyTuning();
}

std::unique_ptr<engine::FeatureMask> EditModel::keepMask() const {
  const auto& features = document_.constraints().features;
  if (features.empty()) return nullptr;
  const int w = exemplarWidth(), h = exemplarHeight();
  std::vector<std::uint8_t> all(static_cast<std::size_t>(w) * h, 0);
  for (const engine::FeatureMask& f : features) {
    const std::vector<std::uint8_t> one = engine::fullMask(f, w, h);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] |= one[i];
  }
  return std::make_unique<engine::FeatureMask>(engine::featureFromFullMask(all, w, h, "features"));
}

void EditModel::applyTuning() {
  const engine::ColourTuning& tuning = preview_ ? *preview_ : document_.tuning();
  const std::unique_ptr<engine::FeatureMask> keep = tuning.isIdentity() ? nullptr : keepMask();
  for (std::size_t q = 0; q < 4; ++q)
    tunedViews_[q] = tuning.isIdentity() ? baseViews_[q] : engine::applyColourTuning(baseViews_[q], tuning, keep.get());
  renderTiles();
}

void EditModel::renderTiles() {
  const engine::SynthesizedTileSet& set = session_->tiles();
  tileViews_.assign(set.tiles.size(), {});
  for (std::size_t t = 0; t < set.tiles.size(); ++t) {
    const std::vector<engine::TexelSource>& texels = set.tiles[t].texels;
    std::vector<float>& out = tileViews_[t];
    out.resize(texels.size() * 3);
    for (std::size_t i = 0; i < texels.size(); ++i) {
      const engine::TexelSource& s = texels[i];
      const engine::ExemplarImage& view = tunedViews_[s.quarterTurns & 3u];
      const float* c = view.rgb.data() + (static_cast<std::size_t>(s.y) * view.width + s.x) * 3;
      std::copy(c, c + 3, out.data() + 3 * i);
    }
  }
  ++revision_;
}

void EditModel::syncSession() {
  report_ = session_->update(document_.constraints());
  status_ = reportText();
  renderTiles();
}

std::string EditModel::reportText() const {
  return fmt::format("re-synthesized {} strips, {} tiles in {:.2f} s", report_.strips.size(), report_.tiles.size(),
                     report_.seconds);
}

void EditModel::commit(EditSnapshot next, const std::string& what) {
  next.constraints.validate(options_.synthesis, exemplarWidth(), exemplarHeight());
  next.tuning.validate();
  const bool retune = next.tuning != document_.tuning() || next.constraints.features != document_.constraints().features;
  const bool resynth = next.constraints != document_.constraints();
  const bool previewed = preview_.has_value();
  preview_.reset();
  if (!document_.commit(std::move(next), what)) {
    if (previewed) applyTuning();
    return;
  }
  if (resynth) syncSession();
  if (retune || previewed) applyTuning();
  if (!resynth) status_ = what;
}

int EditModel::segmentFlood(int x, int y, double threshold, const std::string& name) {
  const std::string n = name.empty() ? document_.freshFeatureName("feature") : name;
  if (document_.findFeature(n) >= 0) fail("edit: a feature called '{}' exists already", n);
  engine::FeatureMask f = engine::floodFillFeature(baseViews_[0], x, y, threshold, n);
  if (engine::featureArea(f) == 0) fail("edit: flood fill at ({}, {}) found no texels", x, y);
  const std::int64_t area = engine::featureArea(f);
  commit(withFeature(document_.current(), std::move(f)),
         fmt::format("segment {} by flood fill at ({}, {}), threshold {:.3f}", n, x, y, threshold));
  selected_ = static_cast<int>(document_.constraints().features.size()) - 1;
  status_ = fmt::format("feature {}: {} texels (flood fill at ({}, {}), threshold {:.3f})", n, area, x, y, threshold);
  return selected_;
}

void EditModel::addSeed(bool foreground, int x, int y) {
  if (x < 0 || y < 0 || x >= exemplarWidth() || y >= exemplarHeight()) return;
  std::vector<std::array<int, 2>>& seeds = foreground ? fg_ : bg_;
  const std::array<int, 2> p{x, y};
  if (std::find(seeds.begin(), seeds.end(), p) != seeds.end()) return;
  std::vector<std::array<int, 2>>& other = foreground ? bg_ : fg_;
  other.erase(std::remove(other.begin(), other.end(), p), other.end());  // the last stroke wins
  seeds.push_back(p);
  ++revision_;
}

void EditModel::clearSeeds() {
  fg_.clear();
  bg_.clear();
  ++revision_;
}

int EditModel::segmentGraphCut(double smoothness, const std::string& name) {
  const std::string n = name.empty() ? document_.freshFeatureName("feature") : name;
  if (document_.findFeature(n) >= 0) fail("edit: a feature called '{}' exists already", n);
  if (fg_.empty() || bg_.empty()) fail("edit: the graph cut needs foreground and background seeds");
  // The cut runs inside the seeds' bounding box (+ a margin): scribbling
  // background around a feature confines it there, instead of the colour
  // model also taking every look-alike elsewhere in the exemplar.
  constexpr int kMargin = 2;
  int x0 = exemplarWidth(), y0 = exemplarHeight(), x1 = 0, y1 = 0;
  for (const auto* seeds : {&fg_, &bg_})
    for (const auto& [x, y] : *seeds) {
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
    }
  x0 = std::max(0, x0 - kMargin), y0 = std::max(0, y0 - kMargin);
  x1 = std::min(exemplarWidth(), x1 + kMargin), y1 = std::min(exemplarHeight(), y1 + kMargin);
  engine::ExemplarImage crop{x1 - x0, y1 - y0, {}};
  for (int y = y0; y < y1; ++y) {
    const float* row = baseViews_[0].rgb.data() + (static_cast<std::size_t>(y) * exemplarWidth() + x0) * 3;
    crop.rgb.insert(crop.rgb.end(), row, row + 3 * crop.width);
  }
  auto shifted = [&](const std::vector<std::array<int, 2>>& seeds) {
    std::vector<std::array<int, 2>> out;
    for (const auto& [x, y] : seeds) out.push_back({x - x0, y - y0});
    return out;
  };
  engine::FeatureMask f =
      engine::largestComponent(engine::graphCutFeature(crop, shifted(fg_), shifted(bg_), smoothness, n));
  f.x += x0;
  f.y += y0;
  const std::int64_t area = engine::featureArea(f);
  if (area == 0) fail("edit: the graph cut put no texel in the feature");
  commit(withFeature(document_.current(), std::move(f)),
         fmt::format("segment {} by graph cut ({} + {} seeds)", n, fg_.size(), bg_.size()));
  selected_ = static_cast<int>(document_.constraints().features.size()) - 1;
  status_ = fmt::format("feature {}: {} texels (graph cut, {} + {} seeds)", n, area, fg_.size(), bg_.size());
  clearSeeds();
  return selected_;
}

void EditModel::removeFeature(int feature) {
  const auto& features = document_.constraints().features;
  if (feature < 0 || feature >= static_cast<int>(features.size())) fail("edit: no feature {}", feature);
  const std::string name = features[static_cast<std::size_t>(feature)].name;
  commit(withoutFeature(document_.current(), feature), fmt::format("remove {}", name));
  selected_ = -1;
}

int EditModel::featureAt(int x, int y) const {
  const auto& features = document_.constraints().features;
  for (int i = static_cast<int>(features.size()) - 1; i >= 0; --i) {
    const engine::FeatureMask& f = features[static_cast<std::size_t>(i)];
    if (f.contains(x - f.x, y - f.y)) return i;
  }
  return -1;
}

engine::FeaturePlacement EditModel::placementFor(int feature, const DropTarget& target, double grabX,
                                                 double grabY) const {
  const auto& features = document_.constraints().features;
  if (feature < 0 || feature >= static_cast<int>(features.size())) fail("edit: no feature {}", feature);
  const engine::FeatureMask& f = features[static_cast<std::size_t>(feature)];
  const engine::TileSynthesisOptions& o = options_.synthesis;
  const int w = o.tileSize, h = o.edgeHeight;
  const int gx = static_cast<int>(std::floor(grabX)), gy = static_cast<int>(std::floor(grabY));
  engine::FeaturePlacement p;
  p.feature = feature;
  if (target.kind == DropTarget::Kind::Edge) {
    const engine::SideSignature side =
        engine::tileSignature(o.set, target.tile, o.colours).sides[static_cast<std::size_t>(target.side)];
    const auto [xs, ys] = toSouthFrame(target.side, target.x, target.y, w);
    // Half A: strip (x, y + h/2); half B: strip turned by 180° (canonical_arrangement.h).
    const double s = side.plus ? xs : w - xs;
    const double t = side.plus ? ys + h / 2.0 : h / 2.0 - ys;
    p.target = engine::FeaturePlacement::Target::Edge;
    p.colour = side.colour;
    // Mask texels must stay off the corner samples (s < h/2, s ≥ w − h/2).
    const int lo = f.width <= w - h ? h / 2 : 0;
    p.x = clampOrigin(static_cast<int>(std::floor(s)) - gx, lo, w - lo - f.width);
    p.y = clampOrigin(static_cast<int>(std::floor(t)) - gy, 0, h - f.height);
  } else if (target.kind == DropTarget::Kind::Interior) {
    p.target = engine::FeaturePlacement::Target::Interior;
    p.tile = target.tile;
    const bool fitsFrame = f.width <= w - h && f.height <= w - h;
    const int lo = fitsFrame ? h / 2 : 0;
    p.x = clampOrigin(static_cast<int>(std::floor(target.x)) - gx, lo, w - lo - f.width);
    p.y = clampOrigin(static_cast<int>(std::floor(target.y)) - gy, lo, w - lo - f.height);
  } else {
    fail("edit: the drop point is on no tile");
  }
  return p;
}

void EditModel::place(const engine::FeaturePlacement& placement) {
  const std::string what = "place " + describePlacement(document_.constraints(), placement);
  commit(withPlacement(document_.current(), placement), what);
  status_ = fmt::format("{}: {}", what, reportText());
}

void EditModel::tune(const engine::ColourTuning& tuning) {
  commit(withTuning(document_.current(), tuning),
         fmt::format("tune hue {:.1f} deg, saturation {:.2f}", tuning.hueDegrees, tuning.saturation));
}

void EditModel::previewTuning(const engine::ColourTuning& tuning) {
  tuning.validate();
  preview_ = tuning;
  applyTuning();
}

bool EditModel::undo() {
  preview_.reset();
  const std::string what = document_.undoLabel();
  const EditSnapshot before = document_.current();
  if (!document_.undo()) {
    status_ = "nothing to undo";
    return false;
  }
  if (document_.constraints() != before.constraints) syncSession();
  applyTuning();
  status_ = fmt::format("undo {}: {}", what, reportText());
  return true;
}

bool EditModel::redo() {
  preview_.reset();
  const std::string what = document_.redoLabel();
  const EditSnapshot before = document_.current();
  if (!document_.redo()) {
    status_ = "nothing to redo";
    return false;
  }
  if (document_.constraints() != before.constraints) syncSession();
  applyTuning();
  status_ = fmt::format("redo {}: {}", what, reportText());
  return true;
}

const engine::ResynthesisReport& EditModel::resynthesize() {
  syncSession();
  return report_;
}

void EditModel::save(const std::filesystem::path& tiles, const std::filesystem::path& constraints) {
  const std::filesystem::path tilesPath = tiles.empty() ? options_.tilesPath : tiles;
  const std::filesystem::path constraintsPath = constraints.empty() ? options_.constraintsPath : constraints;
  if (tilesPath.empty() && constraintsPath.empty())
    fail("edit: nowhere to save (start with --tiles OUT.btftiles and/or --constraints C.json)");
  if (session_->constraints() != document_.constraints()) syncSession();
  std::vector<std::string> written;
  if (!constraintsPath.empty()) {
    document_.constraints().save(constraintsPath);
    written.push_back(constraintsPath.string());
  }
  if (!tilesPath.empty()) {
    const engine::TileSynthesisOptions& o = options_.synthesis;
    const engine::ColourTuning& tuning = document_.tuning();
    nlohmann::json metadata = engine::synthesisMetadata(o, options_.exemplarPath.filename().string(), "uniform", "cpu");
    metadata["editor"] = "btftile edit";
    metadata["placements"] = document_.constraints().placements.size();
    if (tuning.isIdentity()) {
      engine::saveBtfTiles(tilesPath, engine::makeTileLibrary(session_->tiles(), *exemplars_, metadata));
    } else {
      metadata["colourTuning"] = {{"hueDegrees", tuning.hueDegrees}, {"saturation", tuning.saturation},
                                  {"gain", tuning.gain}};
      const std::unique_ptr<engine::FeatureMask> keep = keepMask();
      const engine::ShBtf tuned = engine::applyColourTuning(shbtf_, tuning, keep.get());
      const engine::RotatedExemplars turned(engine::Exemplar::fromShBtf(tuned), tuned.shape().lightBands,
                                            tuned.shape().viewBands);
      engine::saveBtfTiles(tilesPath, engine::makeTileLibrary(session_->tiles(), turned, metadata));
    }
    written.push_back(tilesPath.string());
  }
  document_.markSaved();
  status_ = fmt::format("saved {}", fmt::join(written, " and "));
}

}  // namespace btf::app
