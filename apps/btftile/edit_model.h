#pragma once
// The model behind `btftile edit` (issue #7 parts 4 and 5; paper §3.3, Fig.
// 7): the SH exemplar, the light and view it is looked at under, the document
// (features, placements, tuning; edit_document.h), the constrained synthesis
// session that re-synthesizes only what a change affects
// (engine/synth/tile_synthesis_session.h), and the renderings the window
// shows. Every user action — a mouse drop (edit_input.h), a panel widget, a
// script line (edit_script.h) — is one call here, so scripted runs exercise
// exactly what the GUI does.
//
// Colour tuning changes colours, not the synthesis: patches are chosen on the
// untuned exemplar (so the tiles' structure, and `btftile synth --constraints`
// on the same constraints, do not depend on it); the preview shows the tuned
// colours (the image form of applyColourTuning) and Save packs the tiles from
// the tuned SH coefficients, every feature's texels kept as they are.
#include "apps/btftile/edit_document.h"
#include "apps/btftile/edit_layout.h"
#include "engine/codec/shbtf.h"
#include "engine/edit/exemplar_view.h"
#include "engine/synth/rotated_exemplar.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/synth/tile_synthesis_session.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace btf::app {

struct EditModelOptions {
  // set, tileSize, edgeHeight, colours, seed; the rest as `btftile synth`'s
  // defaults, so its --constraints run gives the same tiles.
  engine::TileSynthesisOptions synthesis;
  std::filesystem::path exemplarPath;     // for the tile set's metadata
  std::filesystem::path tilesPath;        // Save writes the tile set here ("": not)
  std::filesystem::path constraintsPath;  // and the constraints JSON here ("": not)
};

// Polar angle θ from the normal and azimuth φ from the tile's +x axis,
// degrees → unit vector in the tile frame.
Eigen::Vector3d directionFromAngles(double thetaDegrees, double phiDegrees);

class EditModel {
public:
  // Synthesizes the whole tile set for `initial` (progress on stderr unless
  // options.synthesis.quiet). Throws btf::Error for invalid options or
  // constraints (naming the element).
  EditModel(engine::ShBtf shbtf, EditModelOptions options, engine::SynthesisConstraints initial = {});
  ~EditModel();
  EditModel(const EditModel&) = delete;
  EditModel& operator=(const EditModel&) = delete;

  // Light / view directions (θ in [0, 90], φ any; degrees). Re-renders.
  void setLight(double thetaDegrees, double phiDegrees);
  void setView(double thetaDegrees, double phiDegrees);
  std::array<double, 2> light() const { return light_; }
  std::array<double, 2> view() const { return view_; }

  // --- Segmentation on the current (untuned) rendering, exemplar texels. Each
  // adds one feature (commit) and selects it; returns its index. An empty
  // `name` gets a fresh "featureN". Throws btf::Error (seed outside, empty
  // result, ...) without changing the document.
  int segmentFlood(int x, int y, double threshold, const std::string& name);
  void addSeed(bool foreground, int x, int y);  // graph-cut scribble texel (outside: ignored)
  void clearSeeds();
  // Graph cut of the seeds, inside their bounding box plus 2 texels; the
  // largest connected part. Clears the seeds on success.
  int segmentGraphCut(double smoothness, const std::string& name);
  void removeFeature(int feature);
  void select(int feature) { selected_ = feature; }
  int selected() const { return selected_; }
  // The topmost (last) feature whose mask holds exemplar texel (x, y); −1 if none.
  int featureAt(int x, int y) const;

  // --- Placement. The placement a drop makes: the texel floor(grab) of the
  // feature's box (grab relative to the box origin, texels) lands on the
  // texel under the drop point, in the strip of the side's colour (Edge: the
  // side turned back to the strip frame, half A for '+' sides, B for '−') or
  // in the tile (Interior: the box kept inside the frame when it fits). The
  // box is clamped into the strip / tile. Throws btf::Error for Kind::None.
  engine::FeaturePlacement placementFor(int feature, const DropTarget& target, double grabX, double grabY) const;
  // Validates, commits and re-synthesizes the affected strips and tiles.
  void place(const engine::FeaturePlacement& placement);
  void tune(const engine::ColourTuning& tuning);  // commit; re-renders
  // Shows `tuning` without committing it (a slider being dragged); the next
  // commit, undo or redo ends the preview. Throws btf::Error when invalid.
  void previewTuning(const engine::ColourTuning& tuning);
  bool undo();  // each re-synthesizes what the restored state changes
  bool redo();
  // Brings the tile set up to the document (normally already: every commit
  // updates); the report of that update.
  const engine::ResynthesisReport& resynthesize();
  // Writes the constraints JSON and the tile set (.btftiles), each atomically,
  // to the paths of the options (or the given ones when not empty).
  void save(const std::filesystem::path& tiles = {}, const std::filesystem::path& constraints = {});

  const EditDocument& document() const { return document_; }
  const engine::TileSynthesisSession& session() const { return *session_; }
  const engine::ResynthesisReport& lastReport() const { return report_; }
  // "re-synthesized N strips, M tiles in X s" of the last update.
  std::string reportText() const;
  const std::string& status() const { return status_; }
  void setStatus(std::string status) { status_ = std::move(status); }
  const std::vector<std::array<int, 2>>& seeds(bool foreground) const { return foreground ? fg_ : bg_; }

  // What the window draws: the tuned rendering of the exemplar and of every
  // tile (EditScene::tiles layout). Changes bump revision().
  const engine::ExemplarImage& exemplarView() const { return tunedViews_[0]; }
  const engine::ExemplarImage& rawExemplarView() const { return baseViews_[0]; }
  const std::vector<std::vector<float>>& tileViews() const { return tileViews_; }
  std::uint64_t revision() const { return revision_; }
  int exemplarWidth() const { return shbtf_.shape().width; }
  int exemplarHeight() const { return shbtf_.shape().height; }
  const EditModelOptions& options() const { return options_; }

private:
  void commit(EditSnapshot next, const std::string& what);
  void syncSession();    // update the session to the document and re-render the tiles
  void renderViews();    // the four turned renderings (light/view change)
  void applyTuning();    // tuned renderings and tile views
  void renderTiles();
  std::unique_ptr<engine::FeatureMask> keepMask() const;  // union of the features; null when none

  engine::ShBtf shbtf_;
  EditModelOptions options_;
  std::unique_ptr<engine::RotatedExemplars> exemplars_;
  std::unique_ptr<engine::TileSynthesisSession> session_;
  EditDocument document_;
  engine::ResynthesisReport report_;
  std::array<double, 2> light_{30, 0}, view_{0, 0};
  // Renderings of the unturned exemplar under the light and view turned by
  // −q quarter turns: what a texel turned by q looks like (rotated_exemplar.h).
  std::array<engine::ExemplarImage, 4> baseViews_, tunedViews_;
  std::vector<std::vector<float>> tileViews_;
  std::optional<engine::ColourTuning> preview_;  // shown instead of the document's tuning
  std::vector<std::array<int, 2>> fg_, bg_;
  int selected_ = -1;
  std::string status_;
  std::uint64_t revision_ = 0;
};

}  // namespace btf::app
