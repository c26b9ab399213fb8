#pragma once
// Where the batched SH fits of a compression run: the CPU (ShFitter, Eigen
// GEMMs) or a GPU kernel (compute/), behind one interface so the compressor
// does not know about Vulkan. Every backend must give the CPU result within
// its stated tolerance.
#include "engine/sh/fit.h"

#include <cstdint>
#include <string>

namespace btf::engine {

class FitBackend {
public:
  virtual ~FitBackend() = default;
  virtual std::string name() const = 0;
  // Same contract as ShFitter<float>::fit (input M × n, output k × n,
  // column-major). `stats` may be null; backends that cannot measure the fit
  // (GPU) leave it untouched.
  virtual void fit(const ShFitter<float>& fitter, const float* input, std::int64_t n, float* output,
                   FitStats* stats = nullptr) = 0;
};

class CpuFitBackend final : public FitBackend {
public:
  std::string name() const override { return "cpu"; }
  void fit(const ShFitter<float>& fitter, const float* input, std::int64_t n, float* output,
           FitStats* stats = nullptr) override {
    fitter.fit(input, n, output, stats);
  }
};

}  // namespace btf::engine
