#pragma once
// The SH fit of engine::ShFitter<float> (CLS or least squares, engine/sh/fit.h;
// paper appendix) on a Vulkan device, for the batched projections of
// `btftile compress`. Same inputs, same outputs, same λ rule; agreement with
// the CPU fitter is within float rounding (tests/gpu/sh_fit_gpu_test.cpp).
//
// Two kernels per chunk of columns: shaders/sh_fit_project.comp.glsl (tiled
// GEMM B' = P·F plus energies) and shaders/sh_fit_solve.comp.glsl (λ per
// column, C = Q·(b'/(Λ+λ))). Columns are processed in chunks sized to a
// memory budget; the chunk buffers are kept for the next call.
#include "compute/buffer.h"
#include "compute/context.h"
#include "compute/pipeline.h"
#include "engine/sh/fit.h"

#include <cstddef>
#include <cstdint>

namespace btf::compute {

class GpuShFitter {
public:
  static constexpr int kMaxBands = 8;  // BTF_SH_FIT_MAX_BANDS
  static constexpr std::size_t kDefaultMemoryBudget = std::size_t{256} << 20;

  // Uploads the fitter's projection, weights and eigen-decomposition; the
  // fitter itself is not kept. `memoryBudgetBytes` bounds the per-chunk device
  // (and staging) buffers. Preconditions: fitter.bands() <= kMaxBands (else
  // btf::Error), `context` outlives this object.
  GpuShFitter(Context& context, const engine::ShFitter<float>& fitter,
              std::size_t memoryBudgetBytes = kDefaultMemoryBudget);
  ~GpuShFitter();
  GpuShFitter(const GpuShFitter&) = delete;
  GpuShFitter& operator=(const GpuShFitter&) = delete;

  int coefficients() const { return k_; }
  int samples() const { return m_; }
  // Columns fitted per submission.
  std::int64_t chunkColumns() const { return chunkColumns_; }

  // As ShFitter<float>::fit: `samples` is M × n column-major (leading
  // dimension M), `coefficients` k × n column-major. Blocks until done. Not
  // safe to call from two threads at once on one object (shared scratch
  // buffers and the context's queue).
  void fit(const float* samples, std::int64_t n, float* coefficients) const;

private:
  void reserve(std::int64_t columns) const;
  void releaseScratch() const;

  Context& context_;
  int k_;
  int m_;
  bool leastSquares_;
  std::int64_t chunkColumns_;
  ComputePipeline project_;
  ComputePipeline solve_;
  Buffer projection_, weights_, eigenvalues_, eigenvectors_;
  // Scratch for one chunk, grown on demand and reused across calls.
  mutable std::int64_t capacity_ = 0;
  mutable Buffer samplesBuffer_, rotated_, energy_, coefficientsBuffer_;
  mutable Buffer uploadStaging_, readbackStaging_;  // only without unified memory
};

}  // namespace btf::compute
