#pragma once
// What `btftile edit` draws where (issue #7 part 4; paper §3.3, Fig. 7): the
// exemplar on the left, the tile set on the right (Planar16 as its 4×4 grid
// of canonical ids, row = id / 4: north and west colours, column = id mod 4:
// south and east colours; Surface96 as 12 × 8), the panel column at the
// right edge; the hit tests that turn a window point into an exemplar texel
// or a drop target (a tile side or a tile interior); and the CPU composite of
// one frame (linear RGB, tone-mapped by the caller as the viewer does).
//
// Frames. Window pixels: x right, y down, (0, 0) at the top-left corner,
// continuous (pixel centres at +0.5). Both the exemplar and the tiles are
// drawn with y UP (the tile frame of canonical_arrangement.h: row 0 of the
// picture is the highest y), so a feature looks the same in the exemplar and
// where it is pinned (a feature texel (bx, by) goes to box origin + (bx, by)
// in strip and tile coordinates, synthesis_constraints.h).
#include "engine/edit/exemplar_view.h"
#include "engine/image/image.h"
#include "engine/synth/feature_mask.h"
#include "engine/tiling/canonical_arrangement.h"

#include <array>
#include <vector>

namespace btf::app {

struct EditRect {
  double x = 0, y = 0, width = 0, height = 0;  // window pixels
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

// Where a dragged feature would land.
struct DropTarget {
  enum class Kind { None, Edge, Interior } kind = Kind::None;
  int tile = -1;  // canonical tile id under the point
  int side = -1;  // Edge: the tile side (kSouth .. kWest) within h/2 of the point
  double x = 0, y = 0;  // the point in tile coordinates (texels, continuous, y up)
};

class EditLayout {
public:
  // Throws btf::Error for non-positive sizes or a tile count other than the
  // set's. The panel takes `panelWidth` pixels at the right edge; the images
  // are scaled by one common factor (whole pixels per texel from 2 up, else
  // fractional) to fill the rest with an 8-pixel margin.
  EditLayout(int windowWidth, int windowHeight, int exemplarWidth, int exemplarHeight, engine::TileSet set,
             int colours, int tileSize, int edgeHeight, int panelWidth);

  int windowWidth() const { return windowWidth_; }
  int windowHeight() const { return windowHeight_; }
  double scale() const { return scale_; }  // window pixels per texel
  const EditRect& exemplarRect() const { return exemplar_; }
  const EditRect& panelRect() const { return panel_; }
  EditRect tileRect(int tile) const;  // the tile's square on screen
  int tileCount() const { return tileCount_; }
  int tileSize() const { return tileSize_; }
  int edgeHeight() const { return edgeHeight_; }
  engine::TileSet set() const { return set_; }
  int colours() const { return colours_; }

  // Window point → exemplar texel coordinates (continuous; x right, y as the
  // exemplar's rows, i.e. texel (floor(ex), floor(ey))). False outside the
  // exemplar.
  bool exemplarPoint(double sx, double sy, double& ex, double& ey) const;
  // Inverse: the window point of continuous exemplar coordinates.
  std::array<double, 2> exemplarToWindow(double ex, double ey) const;
  // Window point → tile target: Edge when the point lies within h/2 texels of
  // a side (the nearest side wins), Interior elsewhere in a tile, None
  // outside every tile.
  DropTarget dropTarget(double sx, double sy) const;
  // The window point of continuous tile coordinates (x, y up) of a tile.
  std::array<double, 2> tileToWindow(int tile, double x, double y) const;

private:
  int windowWidth_, windowHeight_;
  int exemplarWidth_, exemplarHeight_;
  engine::TileSet set_;
  int colours_, tileSize_, edgeHeight_;
  int tileCount_, columns_, rows_;
  double scale_ = 1, gap_ = 4;
  EditRect exemplar_, tiles_, panel_;
};

// Display colour (linear RGB, bright enough to survive the tone map) of an
// edge colour index: distinct hues for the first colours.
std::array<float, 3> edgeColourRgb(int colour);

// Everything one frame shows besides the panel.
struct EditScene {
  const engine::ExemplarImage* exemplar = nullptr;  // tuned, current light and view
  // Per canonical tile, tileSize² linear RGB texels (3 floats each), row-major
  // in the tile frame (y · w + x, y up). Empty: not synthesized yet.
  const std::vector<std::vector<float>>* tiles = nullptr;
  const std::vector<engine::FeatureMask>* features = nullptr;
  int selectedFeature = -1;
  std::vector<std::array<int, 2>> foregroundSeeds, backgroundSeeds;  // exemplar texels
  // A feature being dragged: drawn at the pointer with its grab offset.
  const engine::FeatureMask* dragged = nullptr;
  double pointerX = 0, pointerY = 0;  // window pixels
  double grabX = 0, grabY = 0;        // grabbed point relative to the box origin (texels)
  DropTarget hover;                   // highlighted while dragging
};

// The frame's pixels, windowWidth × windowHeight, linear RGB (the panel
// column is left dark: ImGui draws there).
engine::Image composeEditFrame(const EditLayout& layout, const EditScene& scene);

}  // namespace btf::app
