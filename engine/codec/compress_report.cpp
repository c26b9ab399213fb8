// Text and JSON forms of the compression report.
#include "engine/codec/compressor.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

namespace btf::engine {
namespace {

nlohmann::json errorJson(const ErrorReport& e) {
  return {{"rmse", e.rmse}, {"rmse_quantized", e.rmseQuantized}, {"psnr_db", e.psnr},
          {"psnr_quantized_db", e.psnrQuantized}, {"samples", e.samples}};
}

// The mean is a floating-point sum whose rounding depends on how the columns
// were split into blocks (the memory budget), so it is left out of the
// deterministic form that goes into the .shbtf header.
nlohmann::json statsJson(const FitStats& s, bool withMean) {
  nlohmann::json j = {{"functions", s.functions},
                      {"constrained", s.constrained},
                      {"max_norm2_over_energy", s.maxNormRatio},
                      {"max_norm2", s.maxNorm2}};
  if (withMean) j["mean_norm2"] = s.functions ? s.sumNorm2 / static_cast<double>(s.functions) : 0.0;
  return j;
}

std::string statsLine(const char* what, const FitStats& s, const FitConditioning& c) {
  return fmt::format("  {} fit: {}, {:.1f}% of functions constrained (λ > 0), max ‖c‖²/E {:.4f}, "
                     "mean ‖c‖² {:.4g}, max ‖c‖² {:.4g}\n",
                     what, c.describe(), s.functions ? 100.0 * s.constrained / static_cast<double>(s.functions) : 0.0,
                     s.maxNormRatio, s.functions ? s.sumNorm2 / static_cast<double>(s.functions) : 0.0, s.maxNorm2);
}

}  // namespace

nlohmann::json CompressReport::toJson(bool withTimings) const {
  nlohmann::json j = {
      {"source", source},
      {"width", width},
      {"height", height},
      {"lights", lights},
      {"views", views},
      {"light_bands", lightBands},
      {"view_bands", viewBands},
      {"bits", bits},
      {"fit", fit},
      {"light_conditioning", lightConditioning.describe()},
      {"view_conditioning", viewConditioning.describe()},
      {"light_fit", statsJson(lightStats, withTimings)},
      {"view_fit", statsJson(viewStats, withTimings)},
      {"eval_texels", evalTexels},
      {"peak_value", peakValue},
      {"max_layer_range", maxLayerRange},
      {"train", errorJson(train)},
      {"input_samples", inputSamples},
  };
  if (heldOut.samples > 0) j["held_out"] = errorJson(heldOut);
  if (withTimings) {
    j["backend"] = backend;
    j["block_rows"] = blockRows;
    j["seconds"] = {{"read", secondsRead},         {"light_fit", secondsLightFit}, {"view_fit", secondsViewFit},
                    {"reorder_store", secondsReorder}, {"evaluate", secondsEvaluate}, {"write", secondsWrite},
                    {"total", secondsTotal}};
    j["peak_memory_bytes"] = peakMemory;
    j["output_bytes"] = outputBytes;
    j["compression_ratio_vs_8bit"] = compressionRatio8bit;
    j["compression_ratio_vs_float"] = compressionRatioFloat;
  }
  return j;
}

std::string CompressReport::toText() const {
  std::string out;
  out += fmt::format("compressed {}\n", source);
  out += fmt::format("  {}×{} texels, {} lights × {} views → {}×{} bands ({}×{} coefficients), fit {}, {} bits, {}\n",
                     width, height, lights, views, lightBands, viewBands, lightBands * lightBands,
                     viewBands * viewBands, fit, bits, backend);
  out += statsLine("light", lightStats, lightConditioning);
  out += statsLine("view ", viewStats, viewConditioning);
  out += fmt::format("  error on {} texels (peak value {:.4g}):\n", evalTexels, peakValue);
  out += fmt::format("    training directions  RMSE {:.5f} (PSNR {:.2f} dB), quantized {:.5f} ({:.2f} dB)\n",
                     train.rmse, train.psnr, train.rmseQuantized, train.psnrQuantized);
  if (heldOut.samples > 0)
    out += fmt::format("    held-out directions  RMSE {:.5f} (PSNR {:.2f} dB), quantized {:.5f} ({:.2f} dB)\n",
                       heldOut.rmse, heldOut.psnr, heldOut.rmseQuantized, heldOut.psnrQuantized);
  else
    out += "    held-out directions  n/a (input is not synthetic)\n";
  out += fmt::format("  time: read {:.2f} s, light fit {:.2f} s, view fit {:.2f} s, reorder/store {:.2f} s, "
                     "evaluate {:.2f} s, write {:.2f} s, total {:.2f} s ({} rows per block)\n",
                     secondsRead, secondsLightFit, secondsViewFit, secondsReorder, secondsEvaluate, secondsWrite,
                     secondsTotal, blockRows);
  out += fmt::format("  peak memory {}, output {} — compression ratio {:.1f}:1 vs 8-bit samples, {:.1f}:1 vs float\n",
                     formatBytes(peakMemory), formatBytes(outputBytes), compressionRatio8bit, compressionRatioFloat);
  return out;
}

}  // namespace btf::engine
