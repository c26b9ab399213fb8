#include "engine/codec/double_projection.h"

#include "engine/util/resources.h"

namespace btf::engine {

DoubleProjection::DoubleProjection(int lightBands, int viewBands, const DirectionSet& lights,
                                   const DirectionSet& views, FitMode fit)
    : light_(lightBands, lights.vectors(), lights.solidAngles(), fit),
      view_(viewBands, views.vectors(), views.solidAngles(), fit) {}

void DoubleProjection::project(const float* samples, std::int64_t texelChannels, float* out, FitBackend& backend,
                               std::vector<float>& scratch, ProjectionTimes* times, FitStats* lightStats,
                               FitStats* viewStats) const {
  ProjectionTimes local;
  ProjectionTimes& t = times ? *times : local;
  Stopwatch clock;
  const int kl = light_.coefficients();
  const int numViews = views();
  const std::int64_t block = static_cast<std::int64_t>(kl) * numViews;
  scratch.resize(static_cast<std::size_t>(2 * block * texelChannels));
  float* lightCoeffs = scratch.data();
  float* reordered = scratch.data() + block * texelChannels;
  backend.fit(light_, samples, texelChannels * numViews, lightCoeffs, lightStats);
  t.lightFit += clock.seconds();
  clock.reset();
  // Per (texel, channel) the k_l × V block (column v = fit of view v) becomes
  // V × k_l, so the fit over views sees one contiguous column per j_l.
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < texelChannels; ++b) {
    const float* src = lightCoeffs + b * block;
    float* dst = reordered + b * block;
    for (int v = 0; v < numViews; ++v)
      for (int j = 0; j < kl; ++j) dst[j * numViews + v] = src[v * kl + j];
  }
  t.reorder += clock.seconds();
  clock.reset();
  backend.fit(view_, reordered, texelChannels * kl, out, viewStats);
  t.viewFit += clock.seconds();
}

}  // namespace btf::engine
