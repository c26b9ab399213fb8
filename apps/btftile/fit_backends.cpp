#include "apps/btftile/fit_backends.h"

#include "engine/util/error.h"

#include <fmt/format.h>

#ifdef BTFTILE_HAS_GPU
#include "compute/gpu_fit_backend.h"
#endif

namespace btf::app {
namespace {

#ifdef BTFTILE_HAS_GPU
compute::Result<std::unique_ptr<compute::Context>> gpuContext() {
  compute::ContextOptions options;
  options.validation = compute::validationRequestedByEnvironment();
  return compute::Context::create(options);
}
#endif

}  // namespace

std::unique_ptr<engine::FitBackend> makeFitBackend(const std::string& device, bool quiet) {
  if (device == "cpu") return std::make_unique<engine::CpuFitBackend>();
  if (device != "gpu" && device != "auto") fail("--device: unknown device '{}' (use cpu, gpu or auto)", device);
#ifdef BTFTILE_HAS_GPU
  auto context = gpuContext();
  if (!context.ok()) {
    if (device == "gpu") fail("--device gpu: {}", context.error());
    return std::make_unique<engine::CpuFitBackend>();
  }
  // A CPU Vulkan device (lavapipe) is slower than the CPU path: auto keeps the CPU.
  if (device == "auto" && context.value()->deviceInfo().kind == compute::DeviceKind::Cpu) {
    if (!quiet) fmt::print(stderr, "btftile: only a CPU Vulkan device ({}); fitting on the CPU path\n",
                           context.value()->deviceInfo().name);
    return std::make_unique<engine::CpuFitBackend>();
  }
  return std::make_unique<compute::GpuFitBackend>(std::move(context.value()));
#else
  if (device == "gpu") fail("--device gpu: btftile was built without Vulkan (BTFTILE_GPU=OFF)");
  (void)quiet;
  return std::make_unique<engine::CpuFitBackend>();
#endif
}

}  // namespace btf::app
