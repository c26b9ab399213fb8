#pragma once
// Double SH projection of BTF texels (paper §3.1, Fig. 2): per (texel,
// channel) fit over lights for every view, giving k_l light coefficients as
// functions of the view, then fit each of those over views, giving the k_l × k_v
// matrix C with f(l, v) ≈ y(l)ᵀ C y(v).
#include "engine/btf/directions.h"
#include "engine/codec/fit_backend.h"
#include "engine/sh/fit.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace btf::engine {

struct ProjectionTimes {
  double lightFit = 0, reorder = 0, viewFit = 0;  // seconds, accumulated
  double read = 0;  // seconds reading input inside projectStreamed, accumulated
};

// Reads texel-channels [first, first + count) of a block, V·L floats each in
// BtfSource::readRows order, into `out`. Called from several threads at once.
using SampleReader = std::function<void(std::int64_t first, std::int64_t count, float* out)>;

class DoubleProjection {
public:
  DoubleProjection(int lightBands, int viewBands, const DirectionSet& lights, const DirectionSet& views, FitMode fit);

  const ShFitter<float>& lightFitter() const { return light_; }
  const ShFitter<float>& viewFitter() const { return view_; }
  int lights() const { return light_.samples(); }
  int views() const { return view_.samples(); }
  // Output floats per (texel, channel): k_l · k_v, j_l major.
  int coefficientsPerChannel() const { return light_.coefficients() * view_.coefficients(); }
  // Scratch floats project() needs per (texel, channel) (an upper bound: the
  // CPU path needs only per-thread buffers of a few texel-channels).
  std::uint64_t scratchPerChannel() const { return 2ull * light_.coefficients() * views(); }

  // `samples`: `texelChannels` runs of V·L floats in BtfSource::readRows order
  // ([view][light] per texel and channel). `out`: texelChannels runs of
  // coefficientsPerChannel(). `scratch` is resized as needed and reused.
  void project(const float* samples, std::int64_t texelChannels, float* out, FitBackend& backend,
               std::vector<float>& scratch, ProjectionTimes* times = nullptr, FitStats* lightStats = nullptr,
               FitStats* viewStats = nullptr) const;

  // Whether project() takes the fused CPU path for this backend (the one
  // projectStreamed runs).
  static bool fuses(const FitBackend& backend);
  // The fused CPU path with its input read task by task through `read`, into
  // per-thread buffers of a few texel-channels: the samples go from the reader
  // to the fit through the core's cache, never through a row block in DRAM
  // (the light fit's product is then arithmetic-bound). Same bytes as project().
  void projectStreamed(const SampleReader& read, std::int64_t texelChannels, float* out,
                       ProjectionTimes* times = nullptr, FitStats* lightStats = nullptr,
                       FitStats* viewStats = nullptr) const;

private:
  // The CPU path: per task of a few texel-channels, light fit, reorder and view
  // fit on one thread, so the intermediates stay in cache (same bytes). Input
  // from `samples`, or through `read` when samples is null.
  void projectFused(const float* samples, const SampleReader* read, std::int64_t texelChannels, float* out,
                    ProjectionTimes& times, FitStats* lightStats, FitStats* viewStats) const;

  ShFitter<float> light_;
  ShFitter<float> view_;
};

}  // namespace btf::engine
