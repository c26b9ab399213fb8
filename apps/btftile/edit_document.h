#pragma once
// The document of `btftile edit` (issue #7 part 4; paper §3.3, Fig. 7): what
// the user has made so far — the segmented features, where they are pinned
// (edge strips, tile interiors; engine/synth/synthesis_constraints.h) and the
// colour tuning of the background (engine/edit/colour_tuning.h) — with an
// unlimited undo/redo history of whole snapshots.
//
// Whole snapshots rather than inverse operations: a snapshot is a few masks
// and placements (kilobytes), so storing every state is cheap and undo can
// never drift from what was done. Every user action — mouse, panel or script
// line — ends in commit(), which is the one place the history grows.
#include "engine/edit/colour_tuning.h"
#include "engine/synth/synthesis_constraints.h"

#include <cstddef>
#include <string>
#include <vector>

namespace btf::app {

// One state of the document.
struct EditSnapshot {
  engine::SynthesisConstraints constraints;  // features, placements, corner constraints
  engine::ColourTuning tuning;               // of the background (features kept)
  bool operator==(const EditSnapshot&) const = default;
};

class EditDocument {
public:
  explicit EditDocument(EditSnapshot initial = {}) : current_(std::move(initial)) {}

  const EditSnapshot& current() const { return current_; }
  const engine::SynthesisConstraints& constraints() const { return current_.constraints; }
  const engine::ColourTuning& tuning() const { return current_.tuning; }

  // Makes `next` the current state; the old one goes onto the undo stack
  // (labelled `what`, e.g. "place hole1 on edge colour 1") and the redo stack
  // is cleared. A `next` equal to the current state changes nothing and
  // returns false.
  bool commit(EditSnapshot next, std::string what);
  // Steps back / forward one commit; false (and no change) when there is
  // nothing to undo / redo.
  bool undo();
  bool redo();

  std::size_t undoDepth() const { return undo_.size(); }
  std::size_t redoDepth() const { return redo_.size(); }
  // Label of the commit undo() / redo() would revert / repeat; "" when none.
  std::string undoLabel() const;
  std::string redoLabel() const;
  // True after any commit, undo or redo since the last markSaved().
  bool modified() const { return current_ != saved_; }
  void markSaved() { saved_ = current_; }

  // Index of the feature called `name` in the current constraints, −1 if none.
  int findFeature(const std::string& name) const;
  // A name not used by any current feature: `stem` if free, else stem2, stem3, ...
  std::string freshFeatureName(const std::string& stem) const;

private:
  struct Entry {
    EditSnapshot state;
    std::string what;  // the commit that left this state
  };
  EditSnapshot current_;
  EditSnapshot saved_ = current_;
  std::vector<Entry> undo_, redo_;
};

// Snapshots for the document's actions (pure functions of the old state, so
// the mouse handlers, the panel and the script build them the same way).
// Throws btf::Error when `feature` is out of range.
EditSnapshot withFeature(EditSnapshot state, engine::FeatureMask feature);
EditSnapshot withoutFeature(EditSnapshot state, int feature);  // and its placements
EditSnapshot withPlacement(EditSnapshot state, const engine::FeaturePlacement& placement);
EditSnapshot withTuning(EditSnapshot state, const engine::ColourTuning& tuning);

// "feature hole1 on edge colour 1 at (12, 2)" / "... in tile 5 at (8, 8)".
std::string describePlacement(const engine::SynthesisConstraints& constraints,
                              const engine::FeaturePlacement& placement);

}  // namespace btf::app
