#include "compute/gpu_fit_backend.h"

#include "engine/util/error.h"

namespace btf::compute {

GpuFitBackend::GpuFitBackend(std::unique_ptr<Context> context) : context_(std::move(context)) {}

GpuFitBackend::~GpuFitBackend() { fitters_.clear(); }  // before the context goes

std::string GpuFitBackend::name() const { return "gpu (" + context_->deviceInfo().name + ")"; }

GpuShFitter& GpuFitBackend::upload(const engine::ShFitter<float>& fitter) {
  // The projection (QᵀYᵀ) and the solid angles determine the whole fit, with the mode.
  for (Uploaded& u : fitters_)
    if (u.mode == fitter.mode() && u.projection.rows() == fitter.projection().rows() &&
        u.projection.cols() == fitter.projection().cols() && u.projection == fitter.projection() &&
        u.weights == fitter.weights())
      return *u.gpu;
  constexpr std::size_t kKeep = 4;  // a compression uses two; keep a few
  if (fitters_.size() >= kKeep) fitters_.erase(fitters_.begin());
  fitters_.push_back({fitter.mode(), fitter.projection(), fitter.weights(),
                      std::make_unique<GpuShFitter>(*context_, fitter)});
  return *fitters_.back().gpu;
}

void GpuFitBackend::fit(const engine::ShFitter<float>& fitter, const float* input, std::int64_t n, float* output,
                        engine::FitStats* stats) {
  upload(fitter).fit(input, n, output);
  if (stats) stats->merge(engine::measureFit(fitter, input, n, output));
  if (context_->messageCount() > 0)
    fail("Vulkan validation reported {} message(s) during the GPU fit; first: {}", context_->messageCount(),
         context_->messages().front());
}

}  // namespace btf::compute
