#include "engine/codec/compressor.h"

#include "engine/codec/coefficient_store.h"
#include "engine/codec/compress_eval.h"
#include "engine/codec/double_projection.h"
#include "engine/codec/quantize.h"
#include "engine/codec/shbtf.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace btf::engine {
namespace {

// Memory the process needs besides the row buffers (code, libraries, fitters).
constexpr std::uint64_t kFixedOverhead = 96ull << 20;

}  // namespace

void CompressOptions::validate() const {
  if (lightBands < 1 || lightBands > 16) fail("--light-bands: {} is out of range 1..16", lightBands);
  if (viewBands < 1 || viewBands > 16) fail("--view-bands: {} is out of range 1..16", viewBands);
  if (bits < 1 || bits > 8) fail("--bits: {} is out of range 1..8", bits);
  if (memoryBudget < (128ull << 20)) fail("--mem: {} is too small (at least 128M)", formatBytes(memoryBudget));
  if (evalTexels < 1) fail("--eval-texels must be at least 1");
  if (heldOutDirections < 0) fail("--held-out must not be negative");
}

CompressReport compressBtf(const BtfSource& source, const std::filesystem::path& output,
                           const CompressOptions& options, FitBackend& backend) {
  options.validate();
  Stopwatch total;
  const int width = source.width(), height = source.height(), channels = source.channels();
  const int numLights = static_cast<int>(source.lights().size());
  const int numViews = static_cast<int>(source.views().size());
  const DoubleProjection projection(options.lightBands, options.viewBands, source.lights(), source.views(),
                                    options.fit);
  const ShBtfShape shape{width, height, options.lightBands, options.viewBands, options.bits};
  const int layers = shape.layers();

  CompressReport report;
  report.source = source.description();
  report.backend = backend.name();
  report.width = width;
  report.height = height;
  report.lights = numLights;
  report.views = numViews;
  report.lightBands = options.lightBands;
  report.viewBands = options.viewBands;
  report.bits = options.bits;
  report.fit = fitModeName(options.fit);
  report.lightConditioning = projection.lightFitter().conditioning();
  report.viewConditioning = projection.viewFitter().conditioning();

  // Memory plan: the coefficient store may take up to half of what is left
  // after the fixed overhead; row buffers get the rest.
  const std::uint64_t budget = options.memoryBudget > kFixedOverhead ? options.memoryBudget - kFixedOverhead : 0;
  const std::uint64_t coefficientsPerRow = static_cast<std::uint64_t>(width) * layers;
  const std::uint64_t storeBytes = coefficientsPerRow * height * sizeof(float);
  const std::uint64_t storeInMemory = storeBytes <= budget / 2 ? storeBytes : 0;
  const std::filesystem::path folder = output.has_parent_path() ? output.parent_path() : ".";
  CoefficientStore store(coefficientsPerRow, height, storeInMemory, folder);
  const std::uint64_t samplesPerRow = source.floatsPerRow();
  // Streamed (the CPU fit on a source that reads ranges): each fit task reads
  // its few texel-channels itself, so rows need only their coefficients.
  // Otherwise input floats (+ as much again for a reader's staging), the
  // projection's scratch, the coefficients.
  const bool streamed = DoubleProjection::fuses(backend) && source.readsRanges();
  const std::uint64_t bytesPerRow =
      streamed ? coefficientsPerRow * sizeof(float)
               : (2 * samplesPerRow + projection.scratchPerChannel() * width * channels + coefficientsPerRow) *
                     sizeof(float);
  const std::uint64_t rowBudget = budget - storeInMemory;
  if (rowBudget < bytesPerRow)
    fail("--mem {} is too small for {}: one texel row needs {} (plus {} overhead)", formatBytes(options.memoryBudget),
         report.source, formatBytes(bytesPerRow), formatBytes(kFixedOverhead + storeInMemory));
  // Streamed blocks are bounded by the progress steps only (~16 per run).
  const std::uint64_t rowCap = streamed ? std::max(1, height / 16) : height;
  const int blockRows = static_cast<int>(std::clamp<std::uint64_t>(rowBudget / bytesPerRow, 1, rowCap));
  report.blockRows = blockRows;

  std::vector<float> samples(streamed ? 0 : samplesPerRow * blockRows);
  std::vector<float> scratch;
  std::vector<float> coefficients(coefficientsPerRow * blockRows);
  ProjectionTimes times;
  LayerRange range(layers);
  const std::uint64_t perTexelChannel = samplesPerRow / (static_cast<std::uint64_t>(width) * channels);

  Progress progress("compress", static_cast<std::uint64_t>(height), options.quiet);
  for (int y0 = 0; y0 < height; y0 += blockRows) {
    const int rows = std::min(blockRows, height - y0);
    const std::int64_t texelChannels = static_cast<std::int64_t>(rows) * width * channels;
    if (streamed) {
      const std::uint64_t first = static_cast<std::uint64_t>(y0) * samplesPerRow;
      const SampleReader read = [&](std::int64_t b0, std::int64_t count, float* out) {
        source.readRange(first + static_cast<std::uint64_t>(b0) * perTexelChannel,
                         static_cast<std::uint64_t>(count) * perTexelChannel, out);
      };
      projection.projectStreamed(read, texelChannels, coefficients.data(), &times, &report.lightStats,
                                 &report.viewStats);
    } else {
      Stopwatch step;
      source.readRows(y0, y0 + rows, samples.data());
      report.secondsRead += step.seconds();
      projection.project(samples.data(), texelChannels, coefficients.data(), backend, scratch, &times,
                         &report.lightStats, &report.viewStats);
    }
    Stopwatch step;
    const std::span<const float> block(coefficients.data(), coefficientsPerRow * rows);
    range.update(block);
    store.writeRows(y0, rows, block);
    report.secondsReorder += step.seconds();
    progress.advance(static_cast<std::uint64_t>(rows));
  }
  progress.finish();
  report.secondsLightFit = times.lightFit;
  report.secondsViewFit = times.viewFit;
  report.secondsReorder += times.reorder;
  report.secondsRead += times.read;
  // The buffers of the fit pass are not needed any more.
  std::vector<float>().swap(samples);
  std::vector<float>().swap(scratch);

  const LayerQuantization quantization = LayerQuantization::fromRange(range, options.bits);
  for (int i = 0; i < layers; ++i)
    report.maxLayerRange = std::max(report.maxLayerRange, static_cast<double>(range.max()[static_cast<std::size_t>(i)] -
                                                                              range.min()[static_cast<std::size_t>(i)]));

  Stopwatch step;
  const CompressEvaluation evaluation =
      evaluateCompression(source, store, quantization, shape, options);
  report.secondsEvaluate = step.seconds();
  report.train = evaluation.train;
  report.heldOut = evaluation.heldOut;
  report.evalTexels = evaluation.texels;
  report.peakValue = evaluation.peakValue;

  step.reset();
  report.inputSamples = static_cast<std::uint64_t>(width) * height * channels * numLights * numViews;
  {
    ShBtfWriter writer(output, shape, quantization.scale, quantization.offset,
                       nlohmann::json{{"source", report.source}, {"fit", report.fit},
                                      {"report", report.toJson(/*withTimings=*/false)}});
    std::vector<std::uint8_t> quantized(coefficientsPerRow * blockRows);
    for (int y0 = 0; y0 < height; y0 += blockRows) {
      const int rows = std::min(blockRows, height - y0);
      const std::size_t count = coefficientsPerRow * rows;
      store.readRows(y0, rows, {coefficients.data(), count});
      quantization.quantize({coefficients.data(), count}, {quantized.data(), count});
      writer.writeRows({quantized.data(), count}, rows);
    }
    writer.commit();
  }
  report.secondsWrite = step.seconds();
  report.secondsTotal = total.seconds();
  report.peakMemory = peakResidentBytes();
  report.outputBytes = std::filesystem::file_size(output);
  report.compressionRatio8bit = static_cast<double>(report.inputSamples) / static_cast<double>(report.outputBytes);
  report.compressionRatioFloat = 4 * report.compressionRatio8bit;
  return report;
}

}  // namespace btf::engine
