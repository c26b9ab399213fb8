// Interior synthesis (paper §3.2.4): graph-cut filling inside the tile frame.
#include "engine/synth/tile_interior.h"

#include "engine/util/error.h"

#include <algorithm>

namespace btf::engine {

std::vector<std::uint8_t> interiorRegion(const TileGeometry& geometry, const TileFrame& frame, int overlap,
                                         std::span<const TexelSource> pinned) {
  geometry.validate();
  const int w = geometry.tileSize, n = geometry.half();
  const std::size_t texels = static_cast<std::size_t>(w) * w;
  if (frame.texels.size() != texels || frame.onFrame.size() != texels)
    fail("interior synthesis: frame has {} texels, a {}×{} tile needs {}", frame.texels.size(), w, w, texels);
  if (overlap < 0 || overlap >= n)
    fail("interior synthesis: frame overlap {} must be in [0, {}) (the outermost row of each side stays fixed)",
         overlap, n);
  if (!pinned.empty() && pinned.size() != texels)
    fail("interior synthesis: {} pinned texels for a {}×{} tile", pinned.size(), w, w);
  std::vector<std::uint8_t> region(texels);
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const int border = std::min({x, y, w - 1 - x, w - 1 - y});  // rows from the nearest tile edge
      region[i] = !frame.onFrame[i] ? 1 : border >= n - overlap ? 2 : 0;
      if (!pinned.empty() && !(pinned[i] == kNoSource)) {
        if (frame.onFrame[i] && !(pinned[i] == frame.texels[i]))
          fail("interior synthesis: pinned texel ({}, {}) differs from the frame's content there", x, y);
        region[i] = 0;
      }
    }
  return region;
}

InteriorResult synthesizeInterior(const RotatedExemplars& exemplars, const PatchSources& sources,
                                  const TileGeometry& geometry, const TileFrame& frame, const FillOptions& fill,
                                  int overlap, ErrorMapBackend* backend, std::span<const TexelSource> pinned) {
  const std::vector<std::uint8_t> region = interiorRegion(geometry, frame, overlap, pinned);
  const int w = geometry.tileSize;
  const std::size_t texels = region.size();
  Canvas canvas = frameCanvas(exemplars, geometry, frame);
  for (std::size_t i = 0; i < pinned.size(); ++i)
    if (!(pinned[i] == kNoSource) && !frame.onFrame[i]) {
      const int x = static_cast<int>(i % static_cast<std::size_t>(w)), y = static_cast<int>(i / static_cast<std::size_t>(w));
      canvas.set(x, y, sourceValue(exemplars, pinned[i]), pinned[i]);
    }

  FillOptions options = fill;
  options.initialError.assign(frame.seamError.begin(), frame.seamError.end());
  options.patchWidth = std::min(options.patchWidth, w);
  options.patchHeight = std::min(options.patchHeight, w);
  options.refinePatchWidth = std::min(options.refinePatchWidth, w);
  options.refinePatchHeight = std::min(options.refinePatchHeight, w);
  const FillResult filled = graphCutFill(sources, canvas, region, options, backend);
  if (!filled.stats.filled)
    fail("interior synthesis: the {}×{} interior was not filled within {} patches", w - geometry.edgeHeight,
         w - geometry.edgeHeight, options.maxIterations);

  InteriorResult result;
  result.stats = filled.stats;
  result.placements = filled.placements;
  result.texels.resize(texels);
  result.texelError.resize(texels);
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = canvas.index(x, y);
      result.texels[i] = canvas.source(x, y);
      result.texelError[i] = region[i] ? filled.texelError[i] : frame.seamError[i];
    }
  return result;
}

}  // namespace btf::engine
