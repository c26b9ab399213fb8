#pragma once
// `btftile compress`: double SH projection with CLS (or LS), 8-bit uniform
// quantization per coefficient layer, streamed in row blocks sized to a memory
// budget (paper §3.1 and §5.2). Pipeline per block of rows:
//   read → fit over lights per (texel, channel, view) → transpose →
//   fit over views per (texel, channel, light coefficient) → layer min/max.
// Then the quantization is fixed, errors are measured on an evenly spaced
// subset of texels (all training directions; 200 held-out directions when the
// input is synthetic) and the file is written row by row.
#include "engine/btf/btf_source.h"
#include "engine/codec/fit_backend.h"
#include "engine/sh/fit.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace btf::engine {

struct CompressOptions {
  int lightBands = 5;
  int viewBands = 5;
  FitMode fit = FitMode::Cls;
  int bits = 8;
  std::uint64_t memoryBudget = 2ull << 30;  // bytes, the whole process
  int evalTexels = 1024;                    // texels used for the error report (evenly spaced)
  int heldOutDirections = 200;              // (light, view) pairs, synthetic inputs only
  std::uint64_t seed = 1;                   // held-out directions
  bool quiet = false;
  void validate() const;                    // throws btf::Error naming the option
};

struct ErrorReport {
  double rmse = 0;           // linear radiance units
  double rmseQuantized = 0;  // after quantization to `bits`
  double psnr = 0;           // dB, peak = largest training sample
  double psnrQuantized = 0;
  std::uint64_t samples = 0;
};

struct CompressReport {
  std::string source;
  std::string backend;
  int width = 0, height = 0, lights = 0, views = 0;
  int lightBands = 0, viewBands = 0, bits = 0;
  std::string fit;
  FitConditioning lightConditioning, viewConditioning;
  FitStats lightStats, viewStats;
  ErrorReport train;
  ErrorReport heldOut;  // samples == 0 when the input is not synthetic
  int evalTexels = 0;
  double peakValue = 0;
  double maxLayerRange = 0;  // largest (max - min) of a coefficient layer
  int blockRows = 0;
  double secondsRead = 0, secondsLightFit = 0, secondsViewFit = 0, secondsReorder = 0,
         secondsEvaluate = 0, secondsWrite = 0, secondsTotal = 0;
  std::uint64_t peakMemory = 0;
  std::uint64_t inputSamples = 0;
  std::uint64_t outputBytes = 0;
  double compressionRatio8bit = 0;  // vs 1 byte per sample
  double compressionRatioFloat = 0; // vs 4 bytes per sample

  // Without timings and memory the JSON is deterministic (it goes into the
  // .shbtf header, and the same input must give the same bytes).
  nlohmann::json toJson(bool withTimings = true) const;
  std::string toText() const;
};

CompressReport compressBtf(const BtfSource& source, const std::filesystem::path& output,
                           const CompressOptions& options, FitBackend& backend);

}  // namespace btf::engine
