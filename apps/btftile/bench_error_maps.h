#pragma once
// Micro benchmark of candidate error maps and seam differences (paper §3.2.2):
// the CPU reference (engine::CpuErrorMapBackend) against the Vulkan kernels
// (compute::GpuErrorMapBackend) on one synthetic exemplar, per search space
// (PCA ranks, 0 = the full weighted coefficients). For `btftile bench synth`.
#include "engine/synth/error_map_backend.h"
#include "engine/util/table.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#ifdef BTFTILE_HAS_GPU
#include "compute/context.h"
#endif

namespace btf::app {

// An error-map backend by device name, with the Vulkan context the GPU one
// needs (declared first so it outlives the backend).
struct ErrorMapDevice {
  std::string name;  // "cpu" or "gpu (<Vulkan device name>)"
#ifdef BTFTILE_HAS_GPU
  std::unique_ptr<compute::Context> context;
#endif
  std::unique_ptr<engine::ErrorMapBackend> backend;
  bool cpu = false;  // the CPU reference (engine::CpuErrorMapBackend)
};
// "cpu" or "gpu"; null for "gpu" when no Vulkan device can be used (the
// reason printed to stderr unless quiet). Throws btf::Error for another name.
std::unique_ptr<ErrorMapDevice> openErrorMapDevice(const std::string& device, bool quiet);

struct ErrorMapBenchOptions {
  int exemplarSize = 128;  // texels per side of the exemplar
  int window = 32;         // texels per side of the patch window
  int dims = 1875;         // coefficients per texel (5×5 bands × 3 channels)
  std::vector<int> ranks = {32, 0};  // search spaces; 0 = full
  double fill = 0.5;       // fraction of window texels already filled (random mask)
  std::vector<std::string> devices = {"cpu", "gpu"};  // "gpu" is skipped (with a note) when unavailable
  int repeats = 3;         // timed calls after the first; the median is reported
  std::uint64_t seed = 1;
  bool quiet = false;
};

// One row per (rank, device): first-call seconds (the GPU's includes the
// upload of the space), median seconds of an error map (wall and processor
// time of the whole process, which on a shared machine is the fairer cost;
// lavapipe's threads count in it), median seconds of the seam
// differences of one placement, throughput in G (offset · texel · dim) terms
// per second, and the largest map difference from the CPU map relative to its
// maximum (0 for the CPU row). The search-space construction (PCA) is timed
// once per rank. Deterministic inputs from `seed`; throws btf::Error on bad
// options.
Table benchErrorMaps(const ErrorMapBenchOptions& options);

}  // namespace btf::app
