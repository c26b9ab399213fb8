#include "apps/btftile/batch_shard.h"

#include "engine/util/error.h"

#include <charconv>
#include <cstdlib>

namespace btf::app {
namespace {

std::optional<long long> parseInteger(const std::string& text) {
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

long long variable(const EnvironmentLookup& environment, const std::string& name, std::optional<long long> fallback) {
  const std::optional<std::string> text = environment(name);
  if (!text) {
    if (fallback) return *fallback;
    fail("{} is not set although SLURM_ARRAY_TASK_ID is (not a Slurm job array task?)", name);
  }
  const std::optional<long long> value = parseInteger(*text);
  if (!value) fail("{}={}: not an integer", name, *text);
  return *value;
}

Shard slurmShard(const EnvironmentLookup& environment) {
  const long long id = variable(environment, "SLURM_ARRAY_TASK_ID", std::nullopt);
  const long long min = variable(environment, "SLURM_ARRAY_TASK_MIN", std::nullopt);
  const long long max = variable(environment, "SLURM_ARRAY_TASK_MAX", std::nullopt);
  const long long step = variable(environment, "SLURM_ARRAY_TASK_STEP", 1);
  const long long count = variable(environment, "SLURM_ARRAY_TASK_COUNT", std::nullopt);
  if (step <= 0 || count <= 0 || id < min || id > max || (id - min) % step != 0)
    fail("Slurm array task {} does not fit its array {}-{}:{} of {} tasks", id, min, max, step, count);
  // An array of listed ids (--array=1,4,9) has no index → shard mapping that
  // every task can compute alone.
  if ((max - min) / step + 1 != count)
    fail("Slurm array {}-{}:{} has {} tasks, not a regular range: give each task --shard I/N", min, max, step, count);
  Shard shard;
  shard.index = static_cast<int>((id - min) / step);
  shard.count = static_cast<int>(count);
  shard.source = "Slurm array task " + std::to_string(id);
  return shard;
}

}  // namespace

std::uint64_t stableNameHash(const std::string& name) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  for (unsigned char c : name) {
    hash ^= c;
    hash *= 1099511628211ull;  // FNV prime
  }
  return hash;
}

bool Shard::contains(const std::string& jobName) const {
  return stableNameHash(jobName) % static_cast<std::uint64_t>(count) == static_cast<std::uint64_t>(index);
}

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const bool split = slash != std::string::npos;
  const std::optional<long long> index = split ? parseInteger(text.substr(0, slash)) : std::nullopt;
  const std::optional<long long> count = split ? parseInteger(text.substr(slash + 1)) : std::nullopt;
  if (!index || !count || *count < 1 || *index < 0 || *index >= *count || *count > 1000000)
    fail("--shard {}: expected I/N with 0 ≤ I < N (shard I of N, counted from 0)", text);
  return Shard{static_cast<int>(*index), static_cast<int>(*count), "--shard"};
}

EnvironmentLookup processEnvironment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* value = std::getenv(name.c_str());
    return value ? std::optional<std::string>(value) : std::nullopt;
  };
}

std::optional<Shard> chooseShard(const std::string& option, int shardCount, const EnvironmentLookup& environment) {
  if (shardCount < 0) fail("--shard-count {}: must be at least 1", shardCount);
  if (!option.empty()) {
    Shard shard = parseShard(option);
    if (shardCount > 0 && shardCount != shard.count)
      fail("--shard {} and --shard-count {} disagree on the number of shards", option, shardCount);
    return shard;
  }
  if (environment("SLURM_ARRAY_TASK_ID")) {
    Shard shard = slurmShard(environment);
    if (shardCount > 0 && shardCount != shard.count)
      fail("--shard-count {} disagrees with the Slurm array's {} tasks", shardCount, shard.count);
    return shard;
  }
  if (const std::optional<std::string> text = environment("JOB_COMPLETION_INDEX")) {
    const std::optional<long long> index = parseInteger(*text);
    if (!index || *index < 0) fail("JOB_COMPLETION_INDEX={}: not a non-negative integer", *text);
    if (shardCount == 0)
      fail("JOB_COMPLETION_INDEX={} is set (a Kubernetes Indexed Job): give the Job's completions as --shard-count N",
           *text);
    if (*index >= shardCount)
      fail("JOB_COMPLETION_INDEX={} is not below --shard-count {} (the Job's completions)", *text, shardCount);
    return Shard{static_cast<int>(*index), shardCount, "Kubernetes completion index " + *text};
  }
  if (shardCount > 0)
    fail("--shard-count {} without JOB_COMPLETION_INDEX: outside a Kubernetes Indexed Job give --shard I/N",
         shardCount);
  return std::nullopt;
}

}  // namespace btf::app
