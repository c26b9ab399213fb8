#pragma once
// Subcommands of the btftile CLI. Each lives in its own cmd_<name>.cpp and
// registers itself on the app; main() only dispatches.
#include <CLI/CLI.hpp>

#include <functional>

namespace btf::app {

// Options every subcommand understands.
struct GlobalOptions {
  bool quiet = false;
};

// A subcommand's action runs after parsing; it throws btf::Error on failure.
using Action = std::function<void()>;

void addDevicesCommand(CLI::App& app, const GlobalOptions& global, Action& action);  // cmd_devices.cpp
void addGenCommand(CLI::App& app, const GlobalOptions& global, Action& action);      // cmd_gen.cpp
void addCompressCommand(CLI::App& app, const GlobalOptions& global, Action& action); // cmd_compress.cpp
void addInfoCommand(CLI::App& app, const GlobalOptions& global, Action& action);     // cmd_info.cpp
void addDecodeCommand(CLI::App& app, const GlobalOptions& global, Action& action);   // cmd_decode.cpp
void addBenchCommand(CLI::App& app, const GlobalOptions& global, Action& action);    // cmd_bench.cpp
void addDressCommand(CLI::App& app, const GlobalOptions& global, Action& action);    // cmd_dress.cpp
void addBatchCommand(CLI::App& app, const GlobalOptions& global, Action& action);    // cmd_batch.cpp
void addPreviewCommand(CLI::App& app, const GlobalOptions& global, Action& action);  // cmd_preview.cpp
void addSynthCommand(CLI::App& app, const GlobalOptions& global, Action& action);    // cmd_synth.cpp
void addRenderCommand(CLI::App& app, const GlobalOptions& global, Action& action);   // cmd_render.cpp
void addViewCommand(CLI::App& app, const GlobalOptions& global, Action& action);     // cmd_view.cpp
void addTuneCommand(CLI::App& app, const GlobalOptions& global, Action& action);     // cmd_tune.cpp
void addEditCommand(CLI::App& app, const GlobalOptions& global, Action& action);     // cmd_edit.cpp

}  // namespace btf::app
