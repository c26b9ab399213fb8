#pragma once
// The steps of one batch job: gen (presets only) → compress → synth, each the
// same function its subcommand runs (steps.h), with the job's settings.
#include "apps/btftile/batch_jobs.h"
#include "apps/btftile/commands.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace btf::app {

struct BatchStep {
  std::string name;                 // "gen", "compress", "synth"
  std::filesystem::path output;     // in the library
  // Makes the output at `writeTo` (a staging name beside `output`); the step's
  // inputs are the outputs of the steps before it. Throws btf::Error.
  std::function<void(const std::filesystem::path& writeTo)> run;
};

// `device`: cpu, gpu or auto (compress --device; synth --gpu off/on/auto).
// Tile sets are written without their synthesis times (wall-clock seconds,
// the only bytes of a library that would differ between two runs); the
// manifest records how long each step took.
std::vector<BatchStep> batchSteps(const BatchJob& job, const std::filesystem::path& library, const std::string& device,
                                  const GlobalOptions& stepOptions);

}  // namespace btf::app
