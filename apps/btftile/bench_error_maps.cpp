// Error-map micro benchmark (bench_error_maps.h): what candidate search
// (paper §3.2.2) costs on the CPU reference and on the Vulkan kernels, for
// the full coefficient space and for PCA search spaces.
#include "apps/btftile/bench_error_maps.h"

#include "engine/synth/error_map_backend.h"
#include "engine/synth/exemplar.h"
#include "engine/synth/patch_search.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <memory>
#include <random>

#ifdef BTFTILE_HAS_GPU
#include "compute/instance.h"
#include "compute/patch_error_gpu.h"
#endif

namespace btf::app {
namespace {

// A low-rank exemplar like an SH-BTF's: each coefficient a fixed mix of a few
// smooth spatial fields, damped with its index (higher bands carry less),
// plus noise. PCA then finds real structure, as on measured data.
engine::Exemplar benchExemplar(int size, int dims, std::uint64_t seed) {
  constexpr int kFields = 12;
  std::mt19937 rng(static_cast<std::uint32_t>(engine::mixSeed(seed, 1)));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  float fx[kFields], fy[kFields], phase[kFields];
  for (int m = 0; m < kFields; ++m) {
    fx[m] = 0.6f * u(rng);
    fy[m] = 0.6f * u(rng);
    phase[m] = 3.0f * u(rng);
  }
  std::vector<float> mix(static_cast<std::size_t>(dims) * kFields);
  for (float& a : mix) a = u(rng);
  std::vector<float> data(static_cast<std::size_t>(size) * size * dims);
  float field[kFields];
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      for (int m = 0; m < kFields; ++m) field[m] = std::sin(fx[m] * x + fy[m] * y + phase[m]);
      float* texel = data.data() + (static_cast<std::size_t>(y) * size + x) * dims;
      for (int d = 0; d < dims; ++d) {
        float v = 0;
        for (int m = 0; m < kFields; ++m) v += mix[static_cast<std::size_t>(d) * kFields + m] * field[m];
        texel[d] = v / (1.0f + 0.01f * d) + 0.05f * u(rng);
      }
    }
  return engine::Exemplar::fromData(size, size, dims, std::move(data));
}

// A window-sized canvas: the exemplar block at (size/3, size/5) plus noise,
// each texel filled with probability `fill`.
engine::Canvas benchCanvas(const engine::Exemplar& exemplar, int window, double fill, std::uint64_t seed) {
  std::mt19937 rng(static_cast<std::uint32_t>(engine::mixSeed(seed, 2)));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::bernoulli_distribution keep(fill);
  engine::Canvas canvas(window, window, exemplar.dims());
  std::vector<float> value(static_cast<std::size_t>(exemplar.dims()));
  const int ex = exemplar.width() / 3, ey = exemplar.height() / 5;
  for (int y = 0; y < window; ++y)
    for (int x = 0; x < window; ++x) {
      if (!keep(rng)) continue;
      const float* source = exemplar.texel(ex + x, ey + y);
      for (std::size_t d = 0; d < value.size(); ++d) value[d] = source[d] + 0.02f * u(rng);
      canvas.set(x, y, value.data());
    }
  return canvas;
}

// Processor seconds of this process, all threads (lavapipe's included): on a
// shared machine a fairer cost than wall time.
double processSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double maxRelativeDifference(const engine::ErrorMap& a, const engine::ErrorMap& b) {
  const double scale = *std::max_element(b.error.begin(), b.error.end());
  double worst = 0;
  for (std::size_t i = 0; i < b.error.size(); ++i) worst = std::max(worst, std::abs(a.error[i] - b.error[i]));
  return scale > 0 ? worst / scale : worst;
}

}  // namespace

std::unique_ptr<ErrorMapDevice> openErrorMapDevice(const std::string& device, bool quiet) {
  auto result = std::make_unique<ErrorMapDevice>();
  if (device == "cpu") {
    result->name = "cpu";
    result->cpu = true;
    result->backend = std::make_unique<engine::CpuErrorMapBackend>();
    return result;
  }
  if (device != "gpu") fail("bench: unknown error-map device '{}' (use cpu or gpu)", device);
#ifdef BTFTILE_HAS_GPU
  compute::ContextOptions options;
  options.validation = compute::validationRequestedByEnvironment();
  auto context = compute::Context::create(options);
  if (!context.ok()) {
    if (!quiet) fmt::print(stderr, "bench: skipping gpu error maps: {}\n", context.error());
    return nullptr;
  }
  result->context = std::move(context).value();
  result->name = "gpu (" + result->context->deviceInfo().name + ")";
  result->backend = std::make_unique<compute::GpuErrorMapBackend>(*result->context);
  return result;
#else
  if (!quiet)
    fmt::print(stderr, "bench: skipping gpu error maps: btftile was built without Vulkan (BTFTILE_GPU=OFF)\n");
  return nullptr;
#endif
}

Table benchErrorMaps(const ErrorMapBenchOptions& options) {
  if (options.exemplarSize < 1 || options.window < 1 || options.window > options.exemplarSize || options.dims < 1)
    fail("bench error maps: window {} must lie in 1..exemplar size {}, dims {} ≥ 1", options.window,
         options.exemplarSize, options.dims);
  if (options.repeats < 1) fail("bench error maps: --repeats {} must be ≥ 1", options.repeats);
  Table table({"rank", "dims", "exemplar", "window", "overlap", "offsets", "device", "space_s", "first_s", "map_s",
               "map_cpu_s", "seam_s", "gterms_per_s", "max_rel_diff_vs_cpu"});
  const engine::Exemplar exemplar = benchExemplar(options.exemplarSize, options.dims, options.seed);
  const engine::Canvas canvas = benchCanvas(exemplar, options.window, options.fill, options.seed);
  const engine::PatchWindow window{0, 0, options.window, options.window};
  const int seamX = exemplar.width() / 3, seamY = exemplar.height() / 5;

  std::vector<std::unique_ptr<ErrorMapDevice>> devices;
  for (const std::string& name : options.devices)
    if (auto device = openErrorMapDevice(name, options.quiet)) devices.push_back(std::move(device));

  for (int rank : options.ranks) {
    if (rank < 0 || rank > options.dims) fail("bench error maps: rank {} must lie in 0..{}", rank, options.dims);
    Stopwatch spaceClock;
    const engine::SearchSpace space(exemplar, rank);
    const double spaceSeconds = spaceClock.seconds();
    const int dims = space.dims();
    Stopwatch referenceClock;
    const engine::ErrorMap reference = engine::CpuErrorMapBackend().errorMap(space, canvas, window);
    const double referenceSeconds = referenceClock.seconds();
    const std::size_t offsets = reference.error.size();
    for (const auto& device : devices) {
      // The CPU has nothing to upload: its first call is the reference itself.
      Stopwatch first;
      engine::ErrorMap map = device->cpu ? reference : device->backend->errorMap(space, canvas, window);
      const double firstSeconds = device->cpu ? referenceSeconds : first.seconds();
      // Seams need the full-space upload, which a PCA search does not make: untimed.
      device->backend->seamDifferences(exemplar, canvas, window, seamX, seamY);
      std::vector<double> mapTimes, mapProcessorTimes, seamTimes;
      for (int r = 0; r < options.repeats; ++r) {
        Stopwatch clock;
        const double processor = processSeconds();
        map = device->backend->errorMap(space, canvas, window);
        mapTimes.push_back(clock.seconds());
        mapProcessorTimes.push_back(processSeconds() - processor);
        clock.reset();
        device->backend->seamDifferences(exemplar, canvas, window, seamX, seamY);
        seamTimes.push_back(clock.seconds());
      }
      const double mapSeconds = median(mapTimes);
      const double terms = static_cast<double>(offsets) * reference.overlap * dims;
      table.addRow({static_cast<long long>(rank), static_cast<long long>(dims),
                    fmt::format("{}x{}", exemplar.width(), exemplar.height()),
                    fmt::format("{}x{}", window.width, window.height), static_cast<long long>(reference.overlap),
                    static_cast<long long>(offsets), device->name, spaceSeconds, firstSeconds, mapSeconds,
                    median(mapProcessorTimes), median(seamTimes), mapSeconds > 0 ? terms / mapSeconds * 1e-9 : 0.0,
                    maxRelativeDifference(map, reference)});
      if (!options.quiet)
        fmt::print(stderr, "bench error maps: rank {} ({} dims) {}: map {:.4f} s (first {:.4f} s)\n", rank, dims,
                   device->name, mapSeconds, firstSeconds);
    }
  }
  return table;
}

}  // namespace btf::app
