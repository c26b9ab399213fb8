#pragma once
// The pipeline steps as functions of plain option structs, shared by their
// subcommands (cmd_<step>.cpp) and by `btftile batch`, so a batch job runs
// exactly what the command line would.
#include "apps/btftile/commands.h"
#include "engine/codec/compressor.h"
#include "engine/synth/tile_synthesis.h"

#include <cstdint>
#include <string>
#include <vector>

namespace btf::app {

struct GenOptions {
  std::string preset;
  int size = 64;
  std::string dirs = "ubo2003";
  std::int64_t seed = 1;
  std::string format = "raw";
  std::string samples = "u8";
  std::vector<std::string> params;  // KEY=VALUE
  std::string output;
};
// cmd_gen.cpp. Throws btf::Error for bad options; the output is written atomically.
void runGen(const GenOptions& options, const GlobalOptions& global);

struct CompressArgs {
  std::string input;
  std::string output;
  std::string fit = "cls";
  std::string device = "cpu";
  std::string memory = "2G";
  std::string reportJson;
  engine::CompressOptions options;
};
// cmd_compress.cpp.
void runCompress(const CompressArgs& args, const GlobalOptions& global);

struct SynthArgs {
  std::string input;
  std::string output;
  std::string set = "surface96";
  std::string weights = "uniform";
  std::string gpu = "auto";
  // Off: the file's synthesis times are zero, so the same inputs give the
  // same bytes (batch libraries); the printed summary keeps the real times.
  bool recordTimes = true;
  engine::TileSynthesisOptions options;
};
// cmd_synth.cpp.
void runSynth(const SynthArgs& args, const GlobalOptions& global);

}  // namespace btf::app
