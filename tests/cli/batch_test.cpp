// btftile batch on one machine: a run killed mid-way and run again ends with
// the same bytes as an uninterrupted run, skips what was finished, and leaves
// no temporary files; a changed spec rebuilds its job; bad job files name the
// problem; --status reports each state. Many workers: batch_workers_test.cpp.
#include "batch_test_util.h"

#include "engine/util/file_lease.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <fstream>
#include <thread>

#include <sys/wait.h>

namespace btf::test {
namespace {

// Three small jobs (gen → compress → synth); steps are quick but long enough
// to be interrupted.
const char* kJobs = R"({
  "library": "lib",
  "defaults": {"size": 24, "light_bands": 3, "view_bands": 3, "set": "planar16", "tile_size": 16,
               "edge_height": 4, "rank": 8},
  "jobs": [
    {"name": "a", "preset": "wrinkles"},
    {"name": "b", "preset": "holes", "seed": 2, "size": 32},
    {"name": "c", "preset": "floortile", "size": 32, "light_bands": 2}
  ]
})";

void writeJobs(const std::filesystem::path& dir) { std::ofstream(dir / "jobs.json") << kJobs; }

TEST(Batch, KilledRunResumesToTheSameBytes) {
  ScratchDir dir("batch-resume");
  writeJobs(dir.path());
  const CliResult first = runCli({"batch", "jobs.json", "--device", "cpu"}, dir.path());
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const LibraryBytes reference = libraryOutputs(dir / "lib");
  ASSERT_EQ(reference.size(), 9u);
  std::filesystem::remove_all(dir / "lib");

  // Kill (SIGKILL: no cleanup at all) once job a's manifest records its
  // compress step (a step whose output exists but is not yet recorded is
  // redone on resume, which is right but not what this test checks).
  const pid_t pid = startCli({"batch", "jobs.json", "--device", "cpu"}, dir.path(), dir / "killed.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (readBytes(dir / "lib/a.job.json").find("\"compress\"") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(std::filesystem::exists(dir / "lib/a.shbtf"));
  ASSERT_FALSE(std::filesystem::exists(dir / "lib/c.btftiles")) << "the run finished before it could be interrupted";

  const CliResult resumed = runCli({"batch", "jobs.json", "--device", "cpu"}, dir.path());
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("a: gen — up to date, skipped"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("a: compress — up to date, skipped"), std::string::npos) << resumed.output;
  EXPECT_TRUE(libraryOutputs(dir / "lib") == reference) << "the resumed library differs from the uninterrupted one";
  EXPECT_EQ(leftovers(dir / "lib"), "");

  // A third run has nothing to do.
  const CliResult again = runCli({"batch", "jobs.json", "--device", "cpu"}, dir.path());
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_NE(again.output.find("0 steps run, 9 skipped"), std::string::npos) << again.output;
}

TEST(Batch, ChangedSpecRebuildsOnlyThatJob) {
  ScratchDir dir("batch-spec");
  writeJobs(dir.path());
  ASSERT_EQ(runCli({"-q", "batch", "jobs.json", "--device", "cpu", "--only", "a", "--only", "c"}, dir.path()).exitCode,
            0);
  std::string jobs = kJobs;
  jobs.replace(jobs.find("\"light_bands\": 2"), 16, "\"light_bands\": 3");
  std::ofstream(dir / "jobs.json") << jobs;
  const CliResult run = runCli({"batch", "jobs.json", "--device", "cpu"}, dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("a: compress — up to date, skipped"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[3/3] c: compress →"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[2/3] b: gen →"), std::string::npos) << run.output;
}

TEST(Batch, BadJobFilesNameTheProblem) {
  ScratchDir dir("batch-bad");
  auto expectError = [&](const std::string& text, const std::string& message) {
    std::ofstream(dir / "jobs.json") << text;
    const CliResult r = runCli({"batch", "jobs.json"}, dir.path());
    EXPECT_EQ(r.exitCode, 1) << text;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "lib")) << text;
  };
  expectError("{\"jobs\": [", "jobs.json: line 1, column 11");
  expectError("[1, 2]", "not a JSON object");
  expectError(R"({"jobs": [{"name": "x", "preset": "wrinkles", "lightbands": 3}]})", "unknown key \"lightbands\"");
  expectError(R"({"jobs": [{"name": "x"}]})", "exactly one of \"preset\" or \"input\"");
  expectError(R"({"jobs": [{"name": "../x", "preset": "holes"}]})", "file-name-safe");
  expectError(R"({"jobs": [{"name": "x@y", "preset": "holes"}]})", "file-name-safe");
  expectError(R"({"jobs": [{"name": "x", "input": "missing.btf"}]})", "does not exist");
  expectError(R"({"jobs": [{"name": "x", "preset": "holes", "size": "big"}]})", "must be an integer");
}

std::string statusLine(const std::string& table, const std::string& job, const std::string& step) {
  std::istringstream lines(table);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string j, s;
    words >> j >> s;
    if (j == job && s == step) return line;
  }
  return "";
}

TEST(Batch, StatusReportsEveryStateAndWorkersTakeStaleLeasesOver) {
  ScratchDir dir("batch-status");
  // d's input is not a BTF, so its compress fails. Job files may hold comments.
  std::ofstream(dir / "jobs.json") << "// status test\n" << quickJobs({R"({"name": "d", "input": "notes.txt"})"});
  writeNineDirections(dir / "dirs9.txt");
  std::ofstream(dir / "notes.txt") << "not a BTF\n";
  ASSERT_EQ(runCli({"-q", "batch", "jobs.json", "--device", "cpu", "--only", "a"}, dir.path()).exitCode, 0);
  const CliResult failed = runCli({"batch", "jobs.json", "--device", "cpu", "--only", "d"}, dir.path());
  EXPECT_EQ(failed.exitCode, 1) << failed.output;
  EXPECT_NE(failed.output.find("1 of 1 jobs failed"), std::string::npos) << failed.output;
  // b's gen holder died on another machine long ago; c's is alive there.
  writeForeignLease(dir / "lib/.leases/b@gen.lease", 100, 30);
  writeForeignLease(dir / "lib/.leases/c@gen.lease", 0, 600);

  const CliResult status = runCli({"batch", "jobs.json", "--status"}, dir.path());
  ASSERT_EQ(status.exitCode, 0) << status.output;
  EXPECT_NE(statusLine(status.output, "a", "synth").find("done"), std::string::npos) << status.output;
  EXPECT_NE(statusLine(status.output, "b", "gen").find("stale lease  elsewhere:4242"), std::string::npos)
      << status.output;
  EXPECT_NE(statusLine(status.output, "b", "compress").find("pending"), std::string::npos) << status.output;
  EXPECT_NE(statusLine(status.output, "c", "gen").find("running  elsewhere:4242"), std::string::npos)
      << status.output;
  EXPECT_NE(statusLine(status.output, "d", "compress").find("failed"), std::string::npos) << status.output;
  EXPECT_NE(status.output.find("4 jobs: 1 done, 2 running, 1 failed, 0 pending; 11 steps: 3 done, 1 running, "
                               "1 stale lease, 1 failed, 5 pending"),
            std::string::npos)
      << status.output;

  const CliResult json = runCli({"batch", "jobs.json", "--status", "--json"}, dir.path());
  ASSERT_EQ(json.exitCode, 0) << json.output;
  const nlohmann::json report = nlohmann::json::parse(json.output);
  ASSERT_EQ(report["jobs"].size(), 4u);
  EXPECT_EQ(report["jobs"][0]["state"], "done");
  EXPECT_EQ(report["jobs"][1]["steps"][0]["state"], "stale");
  EXPECT_EQ(report["jobs"][2]["steps"][0]["state"], "running");
  EXPECT_EQ(report["jobs"][3]["steps"][0]["state"], "failed");
  EXPECT_NE(report["jobs"][3]["steps"][0]["detail"].get<std::string>().find("notes.txt"), std::string::npos)
      << "the failure names the input";
  EXPECT_EQ(report["summary"]["steps"]["pending"], 5);

  // A worker takes b's stale lease over at once, and waits for c's until its
  // holder gives it back.
  const pid_t worker = startCli({"batch", "jobs.json", "--device", "cpu", "--only", "b", "--only", "c"}, dir.path(),
                                dir / "worker.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (readBytes(dir / "worker.log").find("c: gen — running on elsewhere:4242") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::filesystem::remove(dir / "lib/.leases/c@gen.lease");
  int exit = 0;
  ::waitpid(worker, &exit, 0);
  const std::string log = readBytes(dir / "worker.log");
  ASSERT_TRUE(WIFEXITED(exit) && WEXITSTATUS(exit) == 0) << log;
  EXPECT_NE(log.find("b: gen — took over the stale lease of elsewhere:4242 (expired "), std::string::npos)
      << log;
  EXPECT_NE(log.find("[2/2] c: gen → "), std::string::npos) << log;
  const CliResult after = runCli({"batch", "jobs.json", "--status"}, dir.path());
  EXPECT_NE(statusLine(after.output, "b", "gen").find("took over from elsewhere:4242"), std::string::npos)
      << after.output;
  EXPECT_NE(after.output.find("4 jobs: 3 done, 0 running, 1 failed"), std::string::npos) << after.output;
  EXPECT_EQ(leftovers(dir / "lib"), "");
}

}  // namespace
}  // namespace btf::test
