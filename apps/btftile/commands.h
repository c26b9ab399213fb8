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

void addDevicesCommand(CLI::App& app, const GlobalOptions& global, Action& action);

}  // namespace btf::app
