#include "apps/btftile/bench.h"

namespace btf::app {

void addBenchCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto* bench = app.add_subcommand("bench", "Benchmarks: what accuracy costs in time (tables, CSV, JSON)");
  bench->require_subcommand(1);
  addBenchCompress(*bench, global, action);
  addBenchSynth(*bench, global, action);
  addBenchDress(*bench, global, action);
  addBenchRender(*bench, global, action);
  addBenchAll(*bench, global, action);
  addBenchBatch(*bench, global, action);
}

}  // namespace btf::app
