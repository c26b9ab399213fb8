// btftile batch with many workers on one library folder: shards partition the
// jobs (from --shard, a Slurm array or a Kubernetes Indexed Job), and workers
// SIGKILLed at random moments never leave a partial output, never run a step
// twice at once, and a rerun completes the library to the same bytes.
#include "batch_test_util.h"

#include "engine/util/file_lease.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <sys/wait.h>

namespace btf::test {
namespace {

// Sets environment variables for one scope (runCli passes the environment on).
class ScopedEnvironment {
public:
  using Values = std::vector<std::pair<std::string, std::string>>;
  explicit ScopedEnvironment(Values values) : values_(std::move(values)) {
    for (const auto& [name, value] : values_) ::setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    for (const auto& [name, value] : values_) ::unsetenv(name.c_str());
  }

private:
  std::vector<std::pair<std::string, std::string>> values_;
};

// The job names of the "batch: shard I/N (...): k of n jobs: a, b" line.
std::set<std::string> shardJobs(const CliResult& run) {
  std::set<std::string> names;
  const std::size_t line = run.output.find("batch: shard ");
  if (line == std::string::npos) return names;
  const std::size_t colon = run.output.find("jobs: ", line);
  const std::size_t end = run.output.find('\n', line);
  if (colon == std::string::npos || colon > end) return names;
  std::istringstream list(run.output.substr(colon + 6, end - colon - 6));
  std::string name;
  while (std::getline(list, name, ',')) names.insert(name.substr(name.find_first_not_of(' ')));
  return names;
}

TEST(BatchWorkers, ShardsPartitionTheJobsWhereverTheIndexComesFrom) {
  ScratchDir dir("batch-shards");
  nlohmann::json jobs = {{"library", "lib"}, {"jobs", nlohmann::json::array()}};
  for (int i = 0; i < 12; ++i) jobs["jobs"].push_back({{"name", "material-" + std::to_string(i)}, {"preset", "holes"}});
  std::ofstream(dir / "jobs.json") << jobs.dump();
  auto dryRun = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"batch", "jobs.json", "--dry-run"};
    args.insert(args.end(), extra.begin(), extra.end());
    return runCli(args, dir.path());
  };

  std::set<std::string> all;
  std::vector<std::set<std::string>> shards;
  for (int i = 0; i < 3; ++i) {
    const CliResult run = dryRun({"--shard", std::to_string(i) + "/3"});
    ASSERT_EQ(run.exitCode, 0) << run.output;
    shards.push_back(shardJobs(run));
    for (const std::string& name : shards.back()) EXPECT_TRUE(all.insert(name).second) << name << " in two shards";
  }
  EXPECT_EQ(all.size(), 12u) << "every job in one shard";
  // FNV-1a-64 of the names mod 3, computed independently: shards must not
  // move between btftile versions while an array runs.
  EXPECT_EQ(shards[0], (std::set<std::string>{"material-2", "material-5", "material-9", "material-10"}));
  EXPECT_EQ(shards[1], (std::set<std::string>{"material-1", "material-4", "material-7", "material-8", "material-11"}));
  EXPECT_EQ(shards[2], (std::set<std::string>{"material-0", "material-3", "material-6"}));

  {
    // Array --array=10-14:2 (ids 10, 12, 14): task 12 is shard 1 of 3.
    ScopedEnvironment slurm(ScopedEnvironment::Values{{"SLURM_ARRAY_TASK_ID", "12"}, {"SLURM_ARRAY_TASK_MIN", "10"},
                             {"SLURM_ARRAY_TASK_MAX", "14"}, {"SLURM_ARRAY_TASK_STEP", "2"},
                             {"SLURM_ARRAY_TASK_COUNT", "3"}});
    const CliResult run = dryRun({});
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_NE(run.output.find("shard 1/3 (Slurm array task 12)"), std::string::npos) << run.output;
    EXPECT_EQ(shardJobs(run), shards[1]);
  }
  {
    ScopedEnvironment slurm(ScopedEnvironment::Values{{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"},
                             {"SLURM_ARRAY_TASK_MAX", "9"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
    const CliResult run = dryRun({});
    EXPECT_EQ(run.exitCode, 1);
    EXPECT_NE(run.output.find("not a regular range: give each task --shard I/N"), std::string::npos) << run.output;
  }
  {
    ScopedEnvironment kubernetes(ScopedEnvironment::Values{{"JOB_COMPLETION_INDEX", "2"}});
    const CliResult run = dryRun({"--shard-count", "3"});
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_NE(run.output.find("shard 2/3 (Kubernetes completion index 2)"), std::string::npos) << run.output;
    EXPECT_EQ(shardJobs(run), shards[2]);
    const CliResult missing = dryRun({});
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.output.find("give the Job's completions as --shard-count N"), std::string::npos)
        << missing.output;
  }
  const CliResult bad = dryRun({"--shard", "3/3"});
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.output.find("0 ≤ I < N"), std::string::npos) << bad.output;
}

std::size_t countOf(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Without reaping it, so its pid stays its own (a kill cannot hit another process).
bool hasExited(pid_t pid) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

struct Interval {
  double start = 0, end = 0;
  std::string worker;
};

// The times each worker ran each step ("job/step" → intervals) from its
// --events file; a step the worker was killed in ends at `killedAt` (taken
// just before the SIGKILL, so before the worker's actual end).
using StepIntervals = std::map<std::string, std::vector<Interval>>;
void readIntervals(const std::filesystem::path& events, double killedAt, StepIntervals& steps, int& killedMidStep) {
  std::istringstream lines(readBytes(events));
  std::string line;
  std::map<std::string, Interval> open;
  while (std::getline(lines, line)) {
    const nlohmann::json e = nlohmann::json::parse(line, nullptr, false);
    if (e.is_discarded()) continue;  // a line cut by the kill
    const std::string key = e["job"].get<std::string>() + "/" + e["step"].get<std::string>();
    const std::string event = e["event"];
    if (event == "start") {
      open[key] = {e["t"].get<double>(), 0, e["worker"].get<std::string>()};
    } else if (open.count(key) && (event == "finish" || event == "fail" || event == "lost" || event == "interrupted")) {
      open[key].end = e["t"].get<double>();
      steps[key].push_back(open[key]);
      open.erase(key);
    }
  }
  for (auto& [key, interval] : open) {
    interval.end = killedAt;  // infinity for a worker that was not killed: overlaps anything after it
    steps[key].push_back(interval);
    ++killedMidStep;
  }
}

TEST(BatchWorkers, KillingWorkersAtRandomMomentsNeverCorruptsOrDoublesAStep) {
  ScratchDir dir("batch-kill");
  std::ofstream(dir / "jobs.json") << quickJobs();
  writeNineDirections(dir / "dirs9.txt");
  const auto started = std::chrono::steady_clock::now();
  const CliResult single = runCli({"-q", "batch", "jobs.json", "--device", "cpu", "--library", "ref"}, dir.path());
  ASSERT_EQ(single.exitCode, 0) << single.output;
  const double stepSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() / 9;  // 3 jobs × 3 steps
  const LibraryBytes reference = libraryOutputs(dir / "ref");
  ASSERT_EQ(reference.size(), 9u);

  // The suite runs 4; scripts/cluster/kill_trials.sh runs more.
  const char* count = std::getenv("BTFTILE_BATCH_KILL_TRIALS");
  const int trials = count ? std::atoi(count) : 4;
  std::mt19937 random(20240611);
  int killedMidStep = 0, takeovers = 0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::filesystem::remove_all(dir / "lib");
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<pid_t> workers;
    std::vector<double> killedAt(2, inf);
    for (int w = 0; w < 2; ++w)
      workers.push_back(startCli({"batch", "jobs.json", "--device", "cpu", "--lease-seconds", "2", "--events",
                                  "events-" + std::to_string(w) + ".jsonl"},
                                 dir.path(), dir / ("worker-" + std::to_string(w) + ".log")));
    // Kill one worker at a random moment of its run: a random time after it
    // started its k-th step (so the moment falls inside the run whatever the
    // machine's speed), and in a third of the trials the other one later.
    const int victim = static_cast<int>(random() % 2);
    std::uniform_real_distribution<double> delay(0.0, 0.25 * stepSeconds);
    std::vector<std::pair<int, int>> kills{{victim, 1 + static_cast<int>(random() % 5)}};
    if (random() % 3 == 0) kills.push_back({1 - victim, kills[0].second + static_cast<int>(random() % 3)});
    for (const auto& [w, k] : kills) {
      const std::filesystem::path events = dir / ("events-" + std::to_string(w) + ".jsonl");
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      const pid_t pid = workers[static_cast<std::size_t>(w)];
      while (countOf(readBytes(events), "\"start\"") < static_cast<std::size_t>(k) && !hasExited(pid) &&
             std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      std::this_thread::sleep_for(std::chrono::duration<double>(delay(random)));
      killedAt[static_cast<std::size_t>(w)] = wallClockSeconds();
      ::kill(pid, SIGKILL);
    }
    for (int w = 0; w < 2; ++w) {
      int status = 0;
      ::waitpid(workers[static_cast<std::size_t>(w)], &status, 0);
      if (killedAt[static_cast<std::size_t>(w)] == inf) {
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
            << readBytes(dir / ("worker-" + std::to_string(w) + ".log"));
      }
    }
    for (const auto& [name, bytes] : libraryOutputs(dir / "lib"))
      EXPECT_TRUE(reference.count(name) && reference.at(name) == bytes) << name << " is partial or differs";

    const CliResult rerun =
        runCli({"batch", "jobs.json", "--device", "cpu", "--lease-seconds", "2", "--events", "events-2.jsonl"},
               dir.path());
    ASSERT_EQ(rerun.exitCode, 0) << rerun.output;
    EXPECT_TRUE(libraryOutputs(dir / "lib") == reference) << "the finished library differs from one worker's";
    EXPECT_EQ(leftovers(dir / "lib"), "");

    StepIntervals steps;
    for (int w = 0; w < 3; ++w)
      readIntervals(dir / ("events-" + std::to_string(w) + ".jsonl"),
                    w < 2 ? killedAt[static_cast<std::size_t>(w)] : inf, steps, killedMidStep);
    for (auto& [key, intervals] : steps) {
      std::sort(intervals.begin(), intervals.end(),
                [](const Interval& a, const Interval& b) { return a.start < b.start; });
      for (std::size_t i = 1; i < intervals.size(); ++i)
        EXPECT_LE(intervals[i - 1].end, intervals[i].start)
            << key << " ran on " << intervals[i - 1].worker << " and " << intervals[i].worker << " at once";
    }
    for (int w = 0; w < 3; ++w) {
      const std::filesystem::path events = dir / ("events-" + std::to_string(w) + ".jsonl");
      if (readBytes(events).find("\"takeover\"") != std::string::npos) ++takeovers;
      std::filesystem::remove(events);
    }
  }
  std::printf("kill trials: %d, steps killed mid-way: %d, workers that took a stale lease over: %d\n", trials,
              killedMidStep, takeovers);
  EXPECT_GT(killedMidStep, 0) << "no kill landed inside a step: the trials tested nothing";
}

}  // namespace
}  // namespace btf::test

namespace btf::test {
namespace {

TEST(BatchWorkers, BenchBatchBuildsTheSameLibraryWithEveryWorkerCount) {
  ScratchDir dir("batch-bench");
  writeNineDirections(dir / "dirs9.txt");
  const CliResult run = runCli({"bench", "batch", "--jobs", "2", "--size", "16", "--bands", "2", "--dirs", "dirs9.txt",
                                "--workers", "1,2", "--modes", "leases", "--out", "out"},
                               dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json rows = nlohmann::json::parse(readBytes(dir / "out/batch.json"));
  ASSERT_GE(rows.size(), 2u) << "1 and 2 workers (and one process on every core, with more than one)";
  for (const auto& row : rows) {
    EXPECT_EQ(row["identical"], "yes") << row.dump();
    EXPECT_GT(row["jobs_per_minute"].get<double>(), 0.0);
  }
  EXPECT_EQ(rows[1]["workers"], 2);
}

}  // namespace
}  // namespace btf::test

namespace btf::test {
namespace {

TEST(BatchWorkers, SigtermGivesBackTheLeaseAtOnce) {
  ScratchDir dir("batch-term");
  std::ofstream(dir / "jobs.json") << quickJobs();
  writeNineDirections(dir / "dirs9.txt");
  const pid_t worker = startCli({"batch", "jobs.json", "--device", "cpu", "--events", "events.jsonl"}, dir.path(),
                                dir / "worker.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (readBytes(dir / "events.jsonl").find("\"start\"") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(worker, SIGTERM);  // what scancel, preemption and pod deletion send
  int status = 0;
  ::waitpid(worker, &status, 0);
  const std::string log = readBytes(dir / "worker.log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << log;
  EXPECT_NE(log.find("gave back the lease of a, step gen"), std::string::npos) << log;
  EXPECT_NE(readBytes(dir / "events.jsonl").find("\"interrupted\""), std::string::npos);
  const CliResult status2 = runCli({"batch", "jobs.json", "--status"}, dir.path());
  EXPECT_EQ(status2.output.find("stale lease "), std::string::npos) << status2.output;
  EXPECT_EQ(runCli({"-q", "batch", "jobs.json", "--device", "cpu"}, dir.path()).exitCode, 0);
  EXPECT_EQ(leftovers(dir / "lib"), "");
}

}  // namespace
}  // namespace btf::test
