#include "apps/btftile/fit_backends.h"

#include "engine/util/error.h"

namespace btf::app {

std::unique_ptr<engine::FitBackend> makeFitBackend(const std::string& device, bool quiet) {
  (void)quiet;
  if (device == "cpu") return std::make_unique<engine::CpuFitBackend>();
  if (device == "gpu" || device == "auto") {
    if (device == "auto") return std::make_unique<engine::CpuFitBackend>();
    fail("--device gpu: the Vulkan fit backend is not built yet");
  }
  fail("--device: unknown device '{}' (use cpu, gpu or auto)", device);
}

}  // namespace btf::app
