// What `btftile edit` draws where, its hit tests and the CPU composite of a
// frame (issue #7 part 4; paper §3.3, Fig. 7). See edit_layout.h.
#include "apps/btftile/edit_layout.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>

namespace btf::app {
namespace {

constexpr double kMargin = 8;        // window pixels around the images
constexpr double kExemplarGap = 24;  // between the exemplar and the tile grid
const std::array<float, 3> kBackground{0.015f, 0.015f, 0.02f};
const std::array<float, 3> kFeatureOutline{6.0f, 5.0f, 0.3f};
const std::array<float, 3> kSelectedOutline{0.3f, 6.0f, 6.0f};
const std::array<float, 3> kForegroundSeed{0.2f, 6.0f, 0.2f};
const std::array<float, 3> kBackgroundSeed{6.0f, 0.2f, 0.2f};
const std::array<float, 3> kHover{20.0f, 20.0f, 20.0f};

// Pixel writes clipped to the frame.
struct Canvas {
  engine::Image& image;
  void set(int x, int y, const std::array<float, 3>& c) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    float* p = image.rgb.data() + (static_cast<std::size_t>(y) * image.width + x) * 3;
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  // Pixels whose centres lie in [x0, x1) × [y0, y1).
  void fill(double x0, double y0, double x1, double y1, const std::array<float, 3>& c) {
    for (int y = static_cast<int>(std::lround(y0)); y < static_cast<int>(std::lround(y1)); ++y)
      for (int x = static_cast<int>(std::lround(x0)); x < static_cast<int>(std::lround(x1)); ++x) set(x, y, c);
  }
  void fill(const EditRect& r, const std::array<float, 3>& c) { fill(r.x, r.y, r.x + r.width, r.y + r.height, c); }
};

void checkPositive(int value, const char* what) {
  if (value <= 0) fail("edit layout: {} is {}, must be positive", what, value);
}

// Outline of a feature's mask texels whose 4-neighbours are outside the mask,
// drawn along the texel sides that face out. `origin` maps a box texel to
// the window corner (top-left) of its square, y up on screen.
template <typename SquareOf>
void drawOutline(Canvas& canvas, const engine::FeatureMask& f, double s, const std::array<float, 3>& colour,
                 SquareOf squareOf) {
  const double line = std::max(1.0, std::floor(s / 4));
  for (int by = 0; by < f.height; ++by)
    for (int bx = 0; bx < f.width; ++bx) {
      if (!f.contains(bx, by)) continue;
      const auto [x0, y0] = squareOf(bx, by);
      if (!f.contains(bx - 1, by)) canvas.fill(x0, y0, x0 + line, y0 + s, colour);
      if (!f.contains(bx + 1, by)) canvas.fill(x0 + s - line, y0, x0 + s, y0 + s, colour);
      if (!f.contains(bx, by + 1)) canvas.fill(x0, y0, x0 + s, y0 + line, colour);  // +y is up on screen
      if (!f.contains(bx, by - 1)) canvas.fill(x0, y0 + s - line, x0 + s, y0 + s, colour);
    }
}

// The band of tile side `side` (kSouth .. kWest) on screen, `depth` pixels deep.
EditRect sideBand(const EditRect& r, int side, double depth) {
  switch (side) {
    case engine::kSouth: return {r.x, r.y + r.height - depth, r.width, depth};
    case engine::kEast: return {r.x + r.width - depth, r.y, depth, r.height};
    case engine::kNorth: return {r.x, r.y, r.width, depth};
    default: return {r.x, r.y, depth, r.height};
  }
}

// A side band, dashed for '−' sides (which receive the strip's half B).
void drawSide(Canvas& canvas, const EditRect& band, bool plus, const std::array<float, 3>& colour) {
  const double dash = 6;
  const bool horizontal = band.width >= band.height;
  const double length = horizontal ? band.width : band.height;
  for (double a = 0; a < length; a += plus ? length : 2 * dash) {
    const double b = plus ? length : std::min(length, a + dash);
    if (horizontal)
      canvas.fill(band.x + a, band.y, band.x + b, band.y + band.height, colour);
    else
      canvas.fill(band.x, band.y + a, band.x + band.width, band.y + b, colour);
  }
}

}  // namespace

EditLayout::EditLayout(int windowWidth, int windowHeight, int exemplarWidth, int exemplarHeight,
                       engine::TileSet set, int colours, int tileSize, int edgeHeight, int panelWidth)
    : windowWidth_(windowWidth), windowHeight_(windowHeight), exemplarWidth_(exemplarWidth),
      exemplarHeight_(exemplarHeight), set_(set), colours_(colours), tileSize_(tileSize), edgeHeight_(edgeHeight) {
  checkPositive(windowWidth, "the window width");
  checkPositive(windowHeight, "the window height");
  checkPositive(exemplarWidth, "the exemplar width");
  checkPositive(exemplarHeight, "the exemplar height");
  checkPositive(tileSize, "the tile size");
  checkPositive(edgeHeight, "the edge height");
  if (panelWidth < 0 || panelWidth >= windowWidth)
    fail("edit layout: a {}-pixel panel does not fit a {}-pixel window", panelWidth, windowWidth);
  tileCount_ = engine::tileCount(set, colours);
  columns_ = tileCount_ == 16 ? 4 : static_cast<int>(std::ceil(std::sqrt(tileCount_ * 1.5)));
  rows_ = (tileCount_ + columns_ - 1) / columns_;

  const double availableWidth = windowWidth - panelWidth - 2 * kMargin - kExemplarGap - (columns_ - 1) * gap_;
  const double availableHeight = windowHeight - 2 * kMargin - (rows_ - 1) * gap_;
  const double byWidth = availableWidth / (exemplarWidth + columns_ * tileSize);
  const double byHeight = availableHeight / std::max(exemplarHeight, rows_ * tileSize);
  scale_ = std::min(byWidth, byHeight);
  if (scale_ <= 0) fail("edit layout: a {}×{} window has no room for the images", windowWidth, windowHeight);
  if (scale_ >= 2) scale_ = std::floor(scale_);  // whole pixels per texel when texels are big enough
  exemplar_ = {kMargin, kMargin, exemplarWidth * scale_, exemplarHeight * scale_};
  tiles_ = {exemplar_.x + exemplar_.width + kExemplarGap, kMargin, columns_ * tileSize * scale_ + (columns_ - 1) * gap_,
            rows_ * tileSize * scale_ + (rows_ - 1) * gap_};
  panel_ = {static_cast<double>(windowWidth - panelWidth), 0, static_cast<double>(panelWidth),
            static_cast<double>(windowHeight)};
}

EditRect EditLayout::tileRect(int tile) const {
  if (tile < 0 || tile >= tileCount_) fail("edit layout: tile {} is outside 0..{}", tile, tileCount_ - 1);
  const double side = tileSize_ * scale_;
  return {tiles_.x + (tile % columns_) * (side + gap_), tiles_.y + (tile / columns_) * (side + gap_), side, side};
}

bool EditLayout::exemplarPoint(double sx, double sy, double& ex, double& ey) const {
  if (!exemplar_.contains(sx, sy)) return false;
  ex = (sx - exemplar_.x) / scale_;
  ey = exemplarHeight_ - (sy - exemplar_.y) / scale_;
  return true;
}

std::array<double, 2> EditLayout::exemplarToWindow(double ex, double ey) const {
  return {exemplar_.x + ex * scale_, exemplar_.y + (exemplarHeight_ - ey) * scale_};
}

DropTarget EditLayout::dropTarget(double sx, double sy) const {
  DropTarget target;
  for (int t = 0; t < tileCount_; ++t) {
    const EditRect r = tileRect(t);
    if (!r.contains(sx, sy)) continue;
    target.tile = t;
    target.x = (sx - r.x) / scale_;
    target.y = tileSize_ - (sy - r.y) / scale_;
    const std::array<double, 4> distance{target.y, tileSize_ - target.x, tileSize_ - target.y, target.x};
    const auto nearest = std::min_element(distance.begin(), distance.end());
    if (*nearest < edgeHeight_ / 2.0) {
      target.kind = DropTarget::Kind::Edge;
      target.side = static_cast<int>(nearest - distance.begin());
    } else {
      target.kind = DropTarget::Kind::Interior;
    }
    return target;
  }
  return target;
}

std::array<double, 2> EditLayout::tileToWindow(int tile, double x, double y) const {
  const EditRect r = tileRect(tile);
  return {r.x + x * scale_, r.y + (tileSize_ - y) * scale_};
}

std::array<float, 3> edgeColourRgb(int colour) {
  static constexpr std::array<std::array<float, 3>, 6> kPalette{{{8.0f, 1.2f, 0.1f},
                                                                 {0.2f, 1.6f, 9.0f},
                                                                 {0.4f, 7.0f, 0.6f},
                                                                 {7.0f, 0.3f, 7.0f},
                                                                 {7.0f, 7.0f, 0.3f},
                                                                 {0.3f, 7.0f, 7.0f}}};
  const auto c = static_cast<std::size_t>(std::max(colour, 0));
  if (c < kPalette.size()) return kPalette[c];
  const float v = 1.0f + static_cast<float>(c % 7);  // past the palette: greys of distinct brightness
  return {v, v, v};
}

engine::Image composeEditFrame(const EditLayout& layout, const EditScene& scene) {
  engine::Image image(layout.windowWidth(), layout.windowHeight());
  Canvas canvas{image};
  canvas.fill(0, 0, image.width, image.height, kBackground);
  const double s = layout.scale();

  // The exemplar, y up.
  const EditRect& er = layout.exemplarRect();
  if (scene.exemplar && scene.exemplar->width > 0) {
    const engine::ExemplarImage& ex = *scene.exemplar;
    for (int py = static_cast<int>(er.y); py < static_cast<int>(er.y + er.height); ++py)
      for (int px = static_cast<int>(er.x); px < static_cast<int>(er.x + er.width); ++px) {
        double fx = 0, fy = 0;
        if (!layout.exemplarPoint(px + 0.5, py + 0.5, fx, fy)) continue;
        const int tx = std::clamp(static_cast<int>(fx), 0, ex.width - 1);
        const int ty = std::clamp(static_cast<int>(fy), 0, ex.height - 1);
        const Eigen::Vector3f c = ex.at(tx, ty);
        canvas.set(px, py, {c.x(), c.y(), c.z()});
      }
  }
  // The window corner (top-left) of exemplar texel (x, y): its upper edge is y + 1.
  auto exemplarSquare = [&layout](int x, int y) { return layout.exemplarToWindow(x, y + 1); };
  if (scene.features)
    for (std::size_t i = 0; i < scene.features->size(); ++i) {
      const engine::FeatureMask& f = (*scene.features)[i];
      drawOutline(canvas, f, s, static_cast<int>(i) == scene.selectedFeature ? kSelectedOutline : kFeatureOutline,
                  [&](int bx, int by) { return exemplarSquare(f.x + bx, f.y + by); });
    }
  for (const auto& seeds : {std::pair{&scene.foregroundSeeds, kForegroundSeed},
                            std::pair{&scene.backgroundSeeds, kBackgroundSeed}})
    for (const auto& [x, y] : *seeds.first) {
      const auto [x0, y0] = exemplarSquare(x, y);
      canvas.fill(x0, y0, x0 + std::max(s, 2.0), y0 + std::max(s, 2.0), seeds.second);
    }

  // The tiles, y up, with their sides in edge colours ('−' sides dashed).
  const int w = layout.tileSize();
  const double band = std::max(2.0, std::round(s));
  const bool hoverEdge = scene.dragged && scene.hover.kind == DropTarget::Kind::Edge;
  const int hoverColour =
      hoverEdge ? engine::tileSignature(layout.set(), scene.hover.tile, layout.colours())
                      .sides[static_cast<std::size_t>(scene.hover.side)]
                      .colour
                : -1;
  for (int t = 0; t < layout.tileCount(); ++t) {
    const EditRect r = layout.tileRect(t);
    const bool have = scene.tiles && static_cast<int>(scene.tiles->size()) > t &&
                      (*scene.tiles)[static_cast<std::size_t>(t)].size() == static_cast<std::size_t>(w) * w * 3;
    for (int py = static_cast<int>(r.y); py < static_cast<int>(r.y + r.height); ++py)
      for (int px = static_cast<int>(r.x); px < static_cast<int>(r.x + r.width); ++px) {
        const int tx = std::clamp(static_cast<int>((px + 0.5 - r.x) / s), 0, w - 1);
        const int ty = std::clamp(w - 1 - static_cast<int>((py + 0.5 - r.y) / s), 0, w - 1);
        if (!have) {
          canvas.set(px, py, {0.08f, 0.08f, 0.08f});
          continue;
        }
        const float* c = (*scene.tiles)[static_cast<std::size_t>(t)].data() + (static_cast<std::size_t>(ty) * w + tx) * 3;
        canvas.set(px, py, {c[0], c[1], c[2]});
      }
    const engine::TileSignature sig = engine::tileSignature(layout.set(), t, layout.colours());
    for (int side = 0; side < engine::kTileSides; ++side) {
      const engine::SideSignature& ss = sig.sides[static_cast<std::size_t>(side)];
      // While an edge is hovered, every side of that colour (the tiles a drop re-synthesizes) lights up.
      const bool lit = ss.colour == hoverColour;
      drawSide(canvas, sideBand(r, side, lit ? 2 * band : band), ss.plus, lit ? kHover : edgeColourRgb(ss.colour));
    }
    if (scene.dragged && scene.hover.kind == DropTarget::Kind::Interior && scene.hover.tile == t)
      for (int side = 0; side < engine::kTileSides; ++side) canvas.fill(sideBand(r, side, band), kHover);
  }

  // The dragged feature under the pointer: its texels as the exemplar shows them.
  if (scene.dragged && scene.exemplar && scene.exemplar->width > 0) {
    const engine::FeatureMask& f = *scene.dragged;
    for (int by = 0; by < f.height; ++by)
      for (int bx = 0; bx < f.width; ++bx) {
        if (!f.contains(bx, by)) continue;
        const int ex = std::clamp(f.x + bx, 0, scene.exemplar->width - 1);
        const int ey = std::clamp(f.y + by, 0, scene.exemplar->height - 1);
        const Eigen::Vector3f c = scene.exemplar->at(ex, ey);
        const double x0 = scene.pointerX + (bx - scene.grabX) * s;
        const double y0 = scene.pointerY - (by + 1 - scene.grabY) * s;
        canvas.fill(x0, y0, x0 + s, y0 + s, {c.x(), c.y(), c.z()});
      }
    drawOutline(canvas, f, s, kSelectedOutline, [&](int bx, int by) {
      return std::array<double, 2>{scene.pointerX + (bx - scene.grabX) * s, scene.pointerY - (by + 1 - scene.grabY) * s};
    });
  }
  return image;
}

}  // namespace btf::app
