#pragma once
// `btftile bench <stage>`: benchmark programs that print a table and write
// CSV + JSON. One file per stage registers its subcommand.
#include "apps/btftile/commands.h"

namespace btf::app {

void addBenchCompress(CLI::App& bench, const GlobalOptions& global, Action& action);  // bench_compress.cpp

}  // namespace btf::app
