// Edge synthesis (paper §3.2.2): graph-cut filling of the strip between two
// corner samples, on a w × h canvas in the strip frame.
#include "engine/synth/edge_strips.h"

#include "engine/synth/patch_search.h"
#include "engine/util/error.h"

#include <algorithm>

namespace btf::engine {

EdgeSynthesisResult synthesizeEdges(const RotatedExemplars& exemplars, const PatchSources& sources,
                                    const TileGeometry& geometry, const std::vector<EdgeStrip>& partialStrips,
                                    const EdgeSynthesisOptions& options, ErrorMapBackend* backend) {
  geometry.validate();
  const int w = geometry.tileSize, h = geometry.edgeHeight, n = geometry.half();
  EdgeSynthesisResult result;
  for (std::size_t colour = 0; colour < partialStrips.size(); ++colour) {
    const EdgeStrip& partial = partialStrips[colour];
    if (partial.width != w || partial.height != h || partial.texels.size() != static_cast<std::size_t>(w) * h)
      fail("edge synthesis: strip {} is {}×{}, expected {}×{}", colour, partial.width, partial.height, w, h);
    Canvas canvas(w, h, exemplars.original().dims());
    std::vector<std::uint8_t> region(static_cast<std::size_t>(w) * h, 0);
    for (int t = 0; t < h; ++t)
      for (int s = 0; s < w; ++s) {
        const bool corner = s < n || s >= w - n;
        const TexelSource source = partial.at(s, t);
        if (corner && source == kNoSource)
          fail("edge synthesis: strip {} texel ({}, {}) must hold its corner sample", colour, s, t);
        if (source == kNoSource)
          region[canvas.index(s, t)] = 1;
        else  // a corner sample or a pinned texel: fixed content
          canvas.set(s, t, sourceValue(exemplars, source), source);
      }
    FillOptions fill = options.fill;
    fill.patchWidth = std::min(fill.patchWidth, w);
    fill.patchHeight = h;
    fill.seed = mixSeed(options.fill.seed, colour);
    const FillResult filled = graphCutFill(sources, canvas, region, fill, backend);
    if (!filled.stats.filled) fail("edge synthesis: strip {} was not filled within {} patches", colour, fill.maxIterations);

    EdgeStrip strip = partial;
    for (int t = 0; t < h; ++t)
      for (int s = 0; s < w; ++s) {
        const std::size_t i = canvas.index(s, t);
        strip.texels[i] = canvas.source(s, t);
        strip.error[i] = filled.texelError[i];
      }
    result.strips.push_back(std::move(strip));
    result.stats.push_back(filled.stats);
  }
  return result;
}

}  // namespace btf::engine
