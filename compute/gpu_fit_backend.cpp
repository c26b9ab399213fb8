#include "compute/gpu_fit_backend.h"

#include "engine/util/error.h"

namespace btf::compute {

GpuFitBackend::GpuFitBackend(std::unique_ptr<Context> context) : context_(std::move(context)) {}

GpuFitBackend::~GpuFitBackend() { fitters_.clear(); }  // before the context goes

std::string GpuFitBackend::name() const { return "gpu (" + context_->deviceInfo().name + ")"; }

void GpuFitBackend::fit(const engine::ShFitter<float>& fitter, const float* input, std::int64_t n, float* output,
                        engine::FitStats* stats) {
  auto& gpu = fitters_[&fitter];
  if (!gpu) gpu = std::make_unique<GpuShFitter>(*context_, fitter);
  gpu->fit(input, n, output);
  if (stats) stats->merge(engine::measureFit(fitter, input, n, output));
  if (context_->messageCount() > 0)
    fail("Vulkan validation reported {} message(s) during the GPU fit; first: {}", context_->messageCount(),
         context_->messages().front());
}

}  // namespace btf::compute
