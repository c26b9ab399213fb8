#include "compute/sh_fit_gpu.h"

#include "compute/commands.h"
#include "shaders/shared_layout.h"

#include <algorithm>
#include <cstring>

namespace btf::compute {
namespace {

static_assert(GpuShFitter::kMaxBands == BTF_SH_FIT_MAX_BANDS);

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

Buffer uploadConstant(Context& context, const float* data, std::size_t count) {
  Buffer buffer = createBuffer(context, count * sizeof(float), kStorage, MemoryUse::Device);
  uploadBuffer(context, buffer, data, count * sizeof(float));
  return buffer;
}

}  // namespace

GpuShFitter::GpuShFitter(Context& context, const engine::ShFitter<float>& fitter, std::size_t memoryBudgetBytes)
    : context_(context),
      k_(fitter.coefficients()),
      m_(fitter.samples()),
      leastSquares_(fitter.mode() == engine::FitMode::LeastSquares) {
  if (fitter.bands() > kMaxBands)
    fail("the GPU SH fit supports up to {} bands, got {} (use the CPU fit)", kMaxBands, fitter.bands());

  // Chunk size: the budget over the bytes a column needs (samples, B', E, C,
  // and staging copies of samples and C on a discrete GPU), within the
  // largest storage-buffer range and workgroup count the device allows.
  const std::int64_t k = k_, m = m_;
  const std::int64_t perColumn = 4 * (m + 2 * k + 1 + (context.unifiedMemory() ? 0 : m + k));
  const std::int64_t tile = BTF_SH_FIT_TILE_COLUMNS;
  std::int64_t chunk = static_cast<std::int64_t>(memoryBudgetBytes) / perColumn;
  chunk = std::min<std::int64_t>(chunk, context.limits().maxStorageBufferRange / (4 * std::max(m, k)));
  chunk = std::min<std::int64_t>(chunk, std::int64_t{context.limits().maxComputeWorkGroupCount[0]} * tile);
  chunkColumns_ = std::max<std::int64_t>(tile, chunk / tile * tile);

  project_ = createComputePipeline(context, "sh_fit_project");
  solve_ = createComputePipeline(context, "sh_fit_solve");
  projection_ = uploadConstant(context, fitter.projection().data(), static_cast<std::size_t>(k * m));
  weights_ = uploadConstant(context, fitter.weights().data(), static_cast<std::size_t>(m));
  eigenvalues_ = uploadConstant(context, fitter.eigenvalues().data(), static_cast<std::size_t>(k));
  eigenvectors_ = uploadConstant(context, fitter.eigenvectors().data(), static_cast<std::size_t>(k * k));
}

GpuShFitter::~GpuShFitter() {
  releaseScratch();
  for (Buffer* b : {&projection_, &weights_, &eigenvalues_, &eigenvectors_}) destroyBuffer(context_, *b);
  destroyPipeline(context_, project_);
  destroyPipeline(context_, solve_);
}

void GpuShFitter::releaseScratch() const {
  for (Buffer* b : {&samplesBuffer_, &rotated_, &energy_, &coefficientsBuffer_, &uploadStaging_, &readbackStaging_})
    destroyBuffer(context_, *b);
  capacity_ = 0;
}

void GpuShFitter::reserve(std::int64_t columns) const {
  const std::int64_t tile = BTF_SH_FIT_TILE_COLUMNS;
  columns = std::min(chunkColumns_, (columns + tile - 1) / tile * tile);
  if (columns <= capacity_) return;
  releaseScratch();
  const auto bytes = [](std::int64_t floats) { return static_cast<VkDeviceSize>(floats) * sizeof(float); };
  samplesBuffer_ = createBuffer(context_, bytes(columns * m_), kStorage, MemoryUse::Device);
  rotated_ = createBuffer(context_, bytes(columns * k_), kStorage, MemoryUse::Device);
  energy_ = createBuffer(context_, bytes(columns), kStorage, MemoryUse::Device);
  coefficientsBuffer_ = createBuffer(context_, bytes(columns * k_), kStorage, MemoryUse::Device);
  if (!samplesBuffer_.data) uploadStaging_ = createBuffer(context_, bytes(columns * m_), 0, MemoryUse::Upload);
  if (!coefficientsBuffer_.data)
    readbackStaging_ = createBuffer(context_, bytes(columns * k_), 0, MemoryUse::Readback);
  capacity_ = columns;
}

void GpuShFitter::fit(const float* samples, std::int64_t n, float* coefficients) const {
  if (n <= 0) return;
  reserve(n);
  const std::int64_t k = k_, m = m_;
  for (std::int64_t j0 = 0; j0 < n; j0 += capacity_) {
    const std::int64_t columns = std::min(capacity_, n - j0);
    const std::size_t inBytes = static_cast<std::size_t>(columns * m) * sizeof(float);
    const std::size_t outBytes = static_cast<std::size_t>(columns * k) * sizeof(float);
    const bool stageIn = samplesBuffer_.data == nullptr;
    const bool stageOut = coefficientsBuffer_.data == nullptr;
    std::memcpy(stageIn ? uploadStaging_.data : samplesBuffer_.data, samples + j0 * m, inBytes);

    const auto count = static_cast<std::uint32_t>(columns);
    const shaders::ShFitProjectConstants project{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(m), count, 0};
    const shaders::ShFitSolveConstants solve{static_cast<std::uint32_t>(k), count, leastSquares_ ? 1u : 0u, 0};
    submitAndWait(context_, [&](VkCommandBuffer cmd) {
      if (stageIn) {
        const VkBufferCopy region{0, 0, inBytes};
        vkCmdCopyBuffer(cmd, uploadStaging_.buffer, samplesBuffer_.buffer, 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
      }
      // x: one invocation per 4 columns (16 per workgroup of 64 columns);
      // y: the 16 invocations that cover the 64 coefficient rows.
      dispatch(cmd, project_, (count + BTF_SH_FIT_COLUMNS_PER_THREAD - 1) / BTF_SH_FIT_COLUMNS_PER_THREAD,
               BTF_SH_FIT_PROJECT_LOCAL_Y, project, {projection_, weights_, samplesBuffer_, rotated_, energy_});
      computeBarrier(cmd);
      dispatch(cmd, solve_, count, 1, solve, {eigenvalues_, eigenvectors_, rotated_, energy_, coefficientsBuffer_});
      if (stageOut) {
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        const VkBufferCopy region{0, 0, outBytes};
        vkCmdCopyBuffer(cmd, coefficientsBuffer_.buffer, readbackStaging_.buffer, 1, &region);
        hostReadBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
      } else {
        hostReadBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
      }
    });
    std::memcpy(coefficients + j0 * k, stageOut ? readbackStaging_.data : coefficientsBuffer_.data, outBytes);
  }
}

}  // namespace btf::compute
