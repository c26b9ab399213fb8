#include "apps/btftile/batch_steps.h"

#include "apps/btftile/steps.h"

namespace btf::app {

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
    steps.push_back({"gen", btf, [gen, stepOptions](const std::filesystem::path& writeTo) {
                       GenOptions o = gen;
                       o.output = writeTo.string();
                       runGen(o, stepOptions);
                     }});
  }
  CompressArgs compress;
  compress.input = btf.string();
  compress.fit = job.text("fit");
  compress.device = device;
  compress.options.lightBands = job.integer("light_bands");
  compress.options.viewBands = job.integer("view_bands");
  compress.options.bits = job.integer("bits");
  const std::filesystem::path shbtf = library / (job.name + ".shbtf");
  steps.push_back({"compress", shbtf, [compress, stepOptions](const std::filesystem::path& writeTo) {
                     CompressArgs o = compress;
                     o.output = writeTo.string();
                     runCompress(o, stepOptions);
                   }});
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
  steps.push_back({"synth", library / (job.name + ".btftiles"),
                   [synth, stepOptions](const std::filesystem::path& writeTo) {
                     SynthArgs o = synth;
                     o.output = writeTo.string();
                     runSynth(o, stepOptions);
                   }});
  return steps;
}

}  // namespace btf::app
