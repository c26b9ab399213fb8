#pragma once
// engine::FitBackend on a Vulkan device: the batched SH fits of `btftile
// compress` run in compute::GpuShFitter, one per fitter (uploads happen once).
// The kernels do not measure the fit, so its statistics come from the inputs
// and outputs on the CPU (engine::measureFit). Any validation message during a
// fit is an error.
#include "compute/context.h"
#include "compute/sh_fit_gpu.h"
#include "engine/codec/fit_backend.h"

#include <vector>
#include <memory>

namespace btf::compute {

class GpuFitBackend final : public engine::FitBackend {
public:
  explicit GpuFitBackend(std::unique_ptr<Context> context);
  ~GpuFitBackend() override;
  std::string name() const override;
  void fit(const engine::ShFitter<float>& fitter, const float* input, std::int64_t n, float* output,
           engine::FitStats* stats) override;
  const Context& context() const { return *context_; }

private:
  // Uploaded fitters, recognised by content: a fitter's address alone is not
  // an identity (a new fitter may reuse a freed one's address).
  struct Uploaded {
    engine::FitMode mode;
    Eigen::MatrixXf projection;
    Eigen::VectorXf weights;
    std::unique_ptr<GpuShFitter> gpu;
  };
  GpuShFitter& upload(const engine::ShFitter<float>& fitter);

  std::unique_ptr<Context> context_;
  std::vector<Uploaded> fitters_;
};

}  // namespace btf::compute
