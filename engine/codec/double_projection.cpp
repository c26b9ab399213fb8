#include "engine/codec/double_projection.h"

#include "engine/util/resources.h"

#include <atomic>
#include <exception>

namespace btf::engine {

DoubleProjection::DoubleProjection(int lightBands, int viewBands, const DirectionSet& lights,
                                   const DirectionSet& views, FitMode fit)
    : light_(lightBands, lights.vectors(), lights.solidAngles(), fit),
      view_(viewBands, views.vectors(), views.solidAngles(), fit) {}

namespace {

// Texel-channels per task of the fused CPU projection: the light fit's input
// (~0.8 MB at 81 × 81 directions) streams in, its output and the reordered
// copy (~0.25 MB each at 5 bands) stay in the core's L2 for the view fit.
constexpr std::int64_t kFusedTexelChannels = 32;

// Per (texel, channel) the k_l × V block (column v = fit of view v) becomes
// V × k_l, so the fit over views sees one contiguous column per j_l.
void reorderBlock(const float* src, float* dst, int kl, int numViews) {
  for (int v = 0; v < numViews; ++v)
    for (int j = 0; j < kl; ++j) dst[j * numViews + v] = src[v * kl + j];
}

}  // namespace

void DoubleProjection::project(const float* samples, std::int64_t texelChannels, float* out, FitBackend& backend,
                               std::vector<float>& scratch, ProjectionTimes* times, FitStats* lightStats,
                               FitStats* viewStats) const {
  ProjectionTimes local;
  ProjectionTimes& t = times ? *times : local;
  if (fuses(backend)) {
    projectFused(samples, nullptr, texelChannels, out, t, lightStats, viewStats);
    return;
  }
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
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < texelChannels; ++b)
    reorderBlock(lightCoeffs + b * block, reordered + b * block, kl, numViews);
  t.reorder += clock.seconds();
  clock.reset();
  backend.fit(view_, reordered, texelChannels * kl, out, viewStats);
  t.viewFit += clock.seconds();
}

bool DoubleProjection::fuses(const FitBackend& backend) {
  return dynamic_cast<const CpuFitBackend*>(&backend) != nullptr;
}

void DoubleProjection::projectStreamed(const SampleReader& read, std::int64_t texelChannels, float* out,
                                       ProjectionTimes* times, FitStats* lightStats, FitStats* viewStats) const {
  ProjectionTimes local;
  projectFused(nullptr, &read, texelChannels, out, times ? *times : local, lightStats, viewStats);
}

void DoubleProjection::projectFused(const float* samples, const SampleReader* read, std::int64_t texelChannels,
                                    float* out, ProjectionTimes& times, FitStats* lightStats,
                                    FitStats* viewStats) const {
  const int kl = light_.coefficients();
  const int numViews = views(), numLights = lights();
  const std::int64_t block = static_cast<std::int64_t>(kl) * numViews;
  const std::int64_t tasks = (texelChannels + kFusedTexelChannels - 1) / kFusedTexelChannels;
  std::vector<FitStats> light(static_cast<std::size_t>(tasks)), view(static_cast<std::size_t>(tasks));
  double seconds[4] = {};  // light fit, reorder, view fit, read, summed over threads
  const std::int64_t columns = static_cast<std::int64_t>(numViews) * numLights;
  // A reader's btf::Error must not leave the parallel region (std::terminate):
  // the first one is kept, the remaining tasks are skipped, then it is rethrown.
  std::exception_ptr readError;
  std::atomic<bool> failed{false};
  Stopwatch wall;
#pragma omp parallel
  {
    std::vector<float> lightCoeffs(static_cast<std::size_t>(kFusedTexelChannels * block));
    std::vector<float> reordered(lightCoeffs.size()), fitScratch, input;
    if (!samples) input.resize(static_cast<std::size_t>(kFusedTexelChannels * columns));
    double mine[4] = {};
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t task = 0; task < tasks; ++task) {
      const std::int64_t b0 = task * kFusedTexelChannels;
      const std::int64_t count = std::min(kFusedTexelChannels, texelChannels - b0);
      Stopwatch clock;
      const float* in = samples ? samples + b0 * columns : input.data();
      if (!samples) {
        if (failed.load(std::memory_order_relaxed)) continue;
        try {
          (*read)(b0, count, input.data());
        } catch (...) {
#pragma omp critical(btf_double_projection_error)
          if (!readError) readError = std::current_exception();
          failed = true;
          continue;
        }
        mine[3] += clock.seconds();
        clock.reset();
      }
      light_.fitSequential(in, count * numViews, lightCoeffs.data(),
                           light[static_cast<std::size_t>(task)], fitScratch);
      mine[0] += clock.seconds();
      clock.reset();
      for (std::int64_t b = 0; b < count; ++b)
        reorderBlock(lightCoeffs.data() + b * block, reordered.data() + b * block, kl, numViews);
      mine[1] += clock.seconds();
      clock.reset();
      view_.fitSequential(reordered.data(), count * kl, out + b0 * coefficientsPerChannel(),
                          view[static_cast<std::size_t>(task)], fitScratch);
      mine[2] += clock.seconds();
    }
#pragma omp critical(btf_double_projection_times)
    for (int i = 0; i < 4; ++i) seconds[i] += mine[i];
  }
  if (readError) std::rethrow_exception(readError);
  // The steps interleave on every thread: split the wall time in proportion
  // to the time the threads spent in each.
  const double elapsed = wall.seconds(), busy = seconds[0] + seconds[1] + seconds[2] + seconds[3];
  const double share = busy > 0 ? elapsed / busy : 0.0;
  times.lightFit += seconds[0] * share;
  times.reorder += seconds[1] * share;
  times.viewFit += seconds[2] * share;
  times.read += seconds[3] * share;
  for (std::size_t task = 0; task < light.size(); ++task) {
    if (lightStats) lightStats->merge(light[task]);
    if (viewStats) viewStats->merge(view[task]);
  }
}

}  // namespace btf::engine
