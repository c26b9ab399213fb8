#include "apps/btftile/batch_steps.h"

#include "apps/btftile/steps.h"

namespace btf::app {
namespace {

// A step's run(): the subcommand's function on its options, writing to the
// staging name it is given.
template <typename Options>
std::function<void(const std::filesystem::path&)> writingTo(Options options,
                                                             void (*run)(const Options&, const GlobalOptions&),
                                                             GlobalOptions global) {
  return [options, run, global](const std::filesystem::path& writeTo) {
    Options o = options;
    o.output = writeTo.string();
    run(o, global);
  };
}

}  // namespace

std::vector<BatchStep> batchSteps(const BatchJob& job, const std::filesystem::path& library, const std::string& device,
                                  const GlobalOptions& stepOptions) {
  std::vector<BatchStep> steps;
  std::filesystem::path btf = job.input;
  if (!job.preset.empty()) {
    btf = library / (job.name + ".btfraw");
    GenOptions gen;
    gen.preset = job.preset;
    gen.size = job.integer("size");
    gen.dirs = job.text("dirs");
    gen.seed = job.integer("seed");
    gen.samples = job.text("samples");
    for (auto it = job.settings["params"].begin(); it != job.settings["params"].end(); ++it)
      gen.params.push_back(it.key() + "=" + (it->is_string() ? it->get<std::string>() : it->dump()));
    steps.push_back({"gen", btf, writingTo(gen, &runGen, stepOptions)});
  }
  CompressArgs compress;
  compress.input = btf.string();
  compress.fit = job.text("fit");
  compress.device = device;
  compress.options.lightBands = job.integer("light_bands");
  compress.options.viewBands = job.integer("view_bands");
  compress.options.bits = job.integer("bits");
  const std::filesystem::path shbtf = library / (job.name + ".shbtf");
  steps.push_back({"compress", shbtf, writingTo(compress, &runCompress, stepOptions)});
  SynthArgs synth;
  synth.input = shbtf.string();
  synth.set = job.text("set");
  synth.gpu = device == "cpu" ? "off" : device == "gpu" ? "on" : "auto";
  synth.recordTimes = false;
  synth.options.method = job.text("method");
  synth.options.tileSize = job.integer("tile_size");
  synth.options.edgeHeight = job.integer("edge_height");
  synth.options.colours = job.integer("colours");
  synth.options.seed = static_cast<std::uint64_t>(job.integer("synth_seed"));
  synth.options.searchRank = job.integer("rank");
  steps.push_back({"synth", library / (job.name + ".btftiles"), writingTo(synth, &runSynth, stepOptions)});
  return steps;
}

}  // namespace btf::app
