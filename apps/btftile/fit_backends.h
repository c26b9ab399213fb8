#pragma once
// Picks where SH fits run: "cpu", "gpu" (Vulkan compute) or "auto".
#include "engine/codec/fit_backend.h"

#include <memory>
#include <string>

namespace btf::app {

// Throws btf::Error for "gpu" when no Vulkan device can be used (saying why).
std::unique_ptr<engine::FitBackend> makeFitBackend(const std::string& device, bool quiet);

}  // namespace btf::app
