#pragma once
// Which jobs of a batch one worker of a job array runs. A job belongs to shard
// FNV-1a-64(job name) mod N: a pure function of its name, so every worker
// agrees without talking to the others, on any machine, whatever the order or
// the number of jobs in the file, and adding a job never moves another one.
//
// The shard comes from --shard I/N, or from the scheduler that started the
// worker:
//   Slurm job array:           SLURM_ARRAY_TASK_ID, _MIN, _MAX, _STEP, _COUNT
//                              (shard (ID − MIN) / STEP of COUNT)
//   Kubernetes Indexed Job:    JOB_COMPLETION_INDEX, with the Job's
//                              completions given as --shard-count N
// and without any of them a worker runs every job.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace btf::app {

struct Shard {
  int index = 0;  // 0 ≤ index < count
  int count = 1;
  std::string source;  // how it was chosen ("--shard", "Slurm array task 4", ...), for messages

  bool contains(const std::string& jobName) const;
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// 64-bit FNV-1a of the bytes of `name`.
std::uint64_t stableNameHash(const std::string& name);

// "I/N" with 0 ≤ I < N; btf::Error naming --shard otherwise.
Shard parseShard(const std::string& text);

// Environment lookup (getenv in the product, a map in tests).
using EnvironmentLookup = std::function<std::optional<std::string>(const std::string& name)>;
EnvironmentLookup processEnvironment();

// The worker's shard: `option` (--shard, "" when not given) first, then the
// Slurm or Kubernetes variables; `shardCount` is --shard-count (0 when not
// given). nullopt: no sharding (every job). btf::Error for contradictory or
// malformed settings, naming the variable.
std::optional<Shard> chooseShard(const std::string& option, int shardCount, const EnvironmentLookup& environment);

}  // namespace btf::app
