// The document of `btftile edit` and its undo/redo history of whole snapshots
// (issue #7 part 4; paper §3.3). See edit_document.h.
#include "apps/btftile/edit_document.h"

#include "engine/util/error.h"

#include <fmt/format.h>

#include <utility>

namespace btf::app {

bool EditDocument::commit(EditSnapshot next, std::string what) {
  if (next == current_) return false;
  undo_.push_back({std::move(current_), std::move(what)});
  current_ = std::move(next);
  redo_.clear();
  return true;
}

bool EditDocument::undo() {
  if (undo_.empty()) return false;
  Entry entry = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({std::move(current_), entry.what});
  current_ = std::move(entry.state);
  return true;
}

bool EditDocument::redo() {
  if (redo_.empty()) return false;
  Entry entry = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({std::move(current_), entry.what});
  current_ = std::move(entry.state);
  return true;
}

std::string EditDocument::undoLabel() const { return undo_.empty() ? std::string() : undo_.back().what; }
std::string EditDocument::redoLabel() const { return redo_.empty() ? std::string() : redo_.back().what; }

int EditDocument::findFeature(const std::string& name) const {
  const auto& features = current_.constraints.features;
  for (std::size_t i = 0; i < features.size(); ++i)
    if (features[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string EditDocument::freshFeatureName(const std::string& stem) const {
  if (findFeature(stem) < 0) return stem;
  for (int n = 2;; ++n) {
    const std::string name = fmt::format("{}{}", stem, n);
    if (findFeature(name) < 0) return name;
  }
}

EditSnapshot withFeature(EditSnapshot state, engine::FeatureMask feature) {
  state.constraints.features.push_back(std::move(feature));
  return state;
}

EditSnapshot withoutFeature(EditSnapshot state, int feature) {
  auto& c = state.constraints;
  if (feature < 0 || feature >= static_cast<int>(c.features.size()))
    fail("edit: feature {} does not exist (the document has {})", feature, c.features.size());
  c.features.erase(c.features.begin() + feature);
  std::vector<engine::FeaturePlacement> kept;
  for (engine::FeaturePlacement p : c.placements) {
    if (p.feature == feature) continue;
    if (p.feature > feature) --p.feature;  // indices after the removed one shift down
    kept.push_back(p);
  }
  c.placements = std::move(kept);
  return state;
}

EditSnapshot withPlacement(EditSnapshot state, const engine::FeaturePlacement& placement) {
  if (placement.feature < 0 || placement.feature >= static_cast<int>(state.constraints.features.size()))
    fail("edit: placement of feature {}: the document has {} features", placement.feature,
         state.constraints.features.size());
  state.constraints.placements.push_back(placement);
  return state;
}

EditSnapshot withTuning(EditSnapshot state, const engine::ColourTuning& tuning) {
  state.tuning = tuning;
  return state;
}

std::string describePlacement(const engine::SynthesisConstraints& constraints,
                              const engine::FeaturePlacement& placement) {
  const bool known = placement.feature >= 0 && placement.feature < static_cast<int>(constraints.features.size());
  const std::string name = known ? constraints.features[static_cast<std::size_t>(placement.feature)].name
                                 : fmt::format("#{}", placement.feature);
  if (placement.target == engine::FeaturePlacement::Target::Edge)
    return fmt::format("feature {} on edge colour {} at ({}, {})", name, placement.colour, placement.x, placement.y);
  return fmt::format("feature {} in tile {} at ({}, {})", name, placement.tile, placement.x, placement.y);
}

}  // namespace btf::app
