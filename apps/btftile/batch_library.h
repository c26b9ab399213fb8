#pragma once
// The library folder of `btftile batch`, as every worker on every machine
// sees it:
//
//   <job>.btfraw, <job>.shbtf, <job>.btftiles    the outputs (complete or absent)
//   <job>.job.json                               the job's manifest: the truth of what is done
//   .leases/<job>@<step>.lease                   who runs a step now (engine/util/file_lease.h)
//   .<job>@<step>@<token>.staging<ext>           a step's output while it is made
//
// A step writes its output to a staging name of its own and the worker
// renames it onto the output only after confirming its lease, so an output
// under its final name is complete and was made by the lease holder. '@' is
// not allowed in job names, so one job's names never match another's.
//
// The manifest records the spec the outputs were made from, the finished
// steps in order, and for each who made it, when, and whether that worker
// took over a stale lease; and the last failure. It is written atomically by
// the holder of a step's lease only, so it changes one step at a time.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace btf::app {

std::filesystem::path manifestPath(const std::filesystem::path& library, const std::string& job);
std::filesystem::path leaseFolder(const std::filesystem::path& library);
std::filesystem::path leasePath(const std::filesystem::path& library, const std::string& job, const std::string& step);
// Where the step writes before its output is published; `token` makes it
// this worker's own; keeps the output's extension (writers pick formats by it).
std::filesystem::path stagingPath(const std::filesystem::path& output, const std::string& job, const std::string& step,
                                  const std::string& token);
// Removes what an interrupted holder of this step left: its staging files
// (and their atomic-write temporaries) and temporaries of the manifest.
// Call only while holding the step's lease. Returns the names removed.
std::vector<std::string> removeLeftovers(const std::filesystem::path& library, const std::string& job,
                                         const std::string& step);

struct StepRecord {
  double finished = 0;       // Unix seconds
  double seconds = 0;        // how long the step ran
  std::string by;            // worker "host:pid"
  std::string tookOverFrom;  // the stale lease's holder it replaced, "" if none
};

struct StepFailure {
  std::string step;
  std::string error;
  std::string by;
  double at = 0;
};

struct JobManifest {
  nlohmann::json spec;                // null: no manifest yet
  std::vector<std::string> done;      // finished steps, in order
  std::map<std::string, StepRecord> steps;
  std::optional<StepFailure> failure;  // the last failure, cleared when that step finishes

  // A missing file is an empty manifest; a file that cannot be parsed is one
  // too, with `problem` saying why (so the job is redone, not trusted).
  static JobManifest read(const std::filesystem::path& path, std::string* problem = nullptr);
  void write(const std::filesystem::path& path) const;  // atomically

  bool lists(const std::string& step) const;
  // Before running `step` for `spec`: a manifest of another spec starts over;
  // otherwise `step` and the steps after it are forgotten (they depend on it).
  void prepareFor(const std::string& step, const nlohmann::json& jobSpec);
  void recordDone(const std::string& step, const StepRecord& record);
  void recordFailure(const StepFailure& failure);
};

}  // namespace btf::app
