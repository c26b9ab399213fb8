// btftile bench batch: library build throughput with 1, 2, 4, ... worker
// processes on this machine sharing one library folder, as array tasks on a
// cluster node would. Two ways to split the work: "leases" (every worker
// walks every job; the step leases divide them, so no worker idles while
// work is left) and "shards" (worker i of N runs --shard i/N, the Slurm and
// Kubernetes way, balanced only as well as the name hash spreads the jobs).
// Each worker runs its steps on `--threads` OpenMP threads; one extra row
// runs one worker on every hardware thread, which is what OpenMP alone gives.
// Speedups are over the mode's first row; at best W workers of T threads go
// min(W·T, cores)/T times as fast as one (ideal_speedup).
// Every library built must be byte-identical to the first one.
#include "apps/btftile/bench.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

extern char** environ;

namespace btf::app {
namespace {

struct BenchBatchArgs {
  int jobs = 12;
  int size = 32;
  int bands = 3;
  std::string dirs = "ubo2003";
  std::vector<int> workers = {1, 2, 4};
  std::vector<std::string> modes = {"leases", "shards"};
  int threads = 1;
  std::string out = "bench-out";
};

std::string selfExecutable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) fail("bench batch: cannot find the btftile binary (/proc/self/exe): {}", ec.message());
  return self.string();
}

nlohmann::json benchJobs(const BenchBatchArgs& args) {
  const char* presets[] = {"wrinkles", "holes", "floortile", "reactdiffuse", "specular"};
  nlohmann::json jobs = nlohmann::json::array();
  for (int i = 0; i < args.jobs; ++i)
    jobs.push_back({{"name", fmt::format("material-{:02}", i)}, {"preset", presets[i % 5]}, {"seed", 1 + i / 5}});
  return {{"library", "lib"},
          {"defaults",
           {{"size", args.size}, {"dirs", args.dirs}, {"light_bands", args.bands}, {"view_bands", args.bands},
            {"set", "planar16"}, {"tile_size", std::min(16, args.size / 2)}, {"edge_height", 4}, {"rank", 8}}},
          {"jobs", jobs}};
}

struct Run {
  double seconds = 0;
  double cpuSeconds = 0;  // user + system of all workers
};

// Starts `workers` btftile processes on one library and waits for them all.
Run runWorkers(const std::string& binary, const std::filesystem::path& jobFile, const std::filesystem::path& library,
               int workers, bool sharded, int threads) {
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e)
    if (!std::string(*e).starts_with("OMP_NUM_THREADS=")) environment.push_back(*e);
  environment.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
  std::vector<char*> envp;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);

  std::filesystem::remove_all(library);
  Stopwatch clock;
  std::vector<pid_t> pids;
  for (int w = 0; w < workers; ++w) {
    std::vector<std::string> args{binary, "-q", "batch", jobFile.string(), "--device", "cpu", "--library",
                                  library.string()};
    if (sharded) args.insert(args.end(), {"--shard", fmt::format("{}/{}", w, workers)});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    if (posix_spawn(&pid, binary.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0)
      fail("bench batch: cannot start {}", binary);
    pids.push_back(pid);
  }
  Run run;
  int failed = 0;
  for (pid_t pid : pids) {
    int status = 0;
    rusage usage{};
    ::wait4(pid, &status, 0, &usage);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failed;
    run.cpuSeconds += static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  }
  run.seconds = clock.seconds();
  if (failed) fail("bench batch: {} of {} workers on {} failed", failed, workers, library.string());
  return run;
}

// Output name → bytes (the outputs only; manifests record times and hosts).
std::map<std::string, std::string> outputs(const std::filesystem::path& library) {
  std::map<std::string, std::string> bytes;
  for (const auto& entry : std::filesystem::directory_iterator(library)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".btfraw" && ext != ".shbtf" && ext != ".btftiles") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    bytes[entry.path().filename().string()] = s.str();
  }
  return bytes;
}

void runBenchBatch(const BenchBatchArgs& args, const GlobalOptions& global) {
  if (args.jobs < 1 || args.workers.empty()) fail("bench batch: need at least one job and one worker count");
  for (const std::string& mode : args.modes)
    if (mode != "leases" && mode != "shards") fail("bench batch: --modes: '{}' is not leases or shards", mode);
  const std::filesystem::path folder = std::filesystem::absolute(args.out) / "batch";
  std::filesystem::create_directories(folder);
  const std::filesystem::path jobFile = folder / "jobs.json";
  BenchBatchArgs absolute = args;  // a direction file, as the job file (beside the libraries) will find it
  if (args.dirs != "ubo2003" && args.dirs != "ubo2014") absolute.dirs = std::filesystem::absolute(args.dirs).string();
  std::ofstream(jobFile) << benchJobs(absolute).dump(2) << "\n";
  const std::string binary = selfExecutable();
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double load[3] = {0, 0, 0};
  ::getloadavg(load, 3);
  if (!global.quiet)
    fmt::print("bench batch: {} jobs ({}² texels, {} directions, {}×{} bands), {} hardware threads, load {:.1f}\n",
               args.jobs, args.size, args.dirs, args.bands, args.bands, hardware, load[0]);

  Table table({"mode", "workers", "threads_per_worker", "jobs", "seconds", "jobs_per_minute", "speedup",
               "ideal_speedup", "cpu_seconds", "identical"});
  std::map<std::string, std::string> reference;
  auto addRun = [&](const std::string& mode, int workers, int threads, double baseline) {
    const std::filesystem::path library = folder / fmt::format("lib-{}-{}x{}", mode, workers, threads);
    if (!global.quiet) fmt::print("bench batch: {} worker(s) × {} thread(s), {} ...\n", workers, threads, mode);
    const Run run = runWorkers(binary, jobFile, library, workers, mode == "shards", threads);
    const auto bytes = outputs(library);
    if (reference.empty()) reference = bytes;
    table.addRow({mode, static_cast<long long>(workers), static_cast<long long>(threads),
                  static_cast<long long>(args.jobs), run.seconds, 60.0 * args.jobs / run.seconds,
                  baseline > 0 ? baseline / run.seconds : 1.0,
                  static_cast<double>(std::min(workers * threads, hardware)) / std::min(args.threads, hardware),
                  run.cpuSeconds,
                  std::string(bytes == reference && bytes.size() == reference.size() ? "yes" : "NO")});
    return run.seconds;
  };
  double firstBaseline = 0;
  for (const std::string& mode : args.modes) {
    double baseline = 0;
    for (int workers : args.workers) {
      const double seconds = addRun(mode, workers, args.threads, baseline);
      if (baseline == 0) baseline = seconds;
    }
    if (firstBaseline == 0) firstBaseline = baseline;
  }
  // Against the first mode's first row (one worker of --threads threads).
  if (hardware != args.threads) addRun("one process", 1, hardware, firstBaseline);
  ::getloadavg(load, 3);
  fmt::print("{}", table.toText());
  fmt::print("load average at the end {:.1f} (the run's wall times are only as good as the machine is idle)\n",
             load[0]);
  table.write(std::filesystem::absolute(args.out) / "batch");
  fmt::print("wrote {} and {}\n", (std::filesystem::absolute(args.out) / "batch.csv").string(),
             (std::filesystem::absolute(args.out) / "batch.json").string());
  for (const auto& row : table.toJson())
    if (row["identical"] != "yes") fail("bench batch: a library differs from the first one");
}

}  // namespace

void addBenchBatch(CLI::App& bench, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BenchBatchArgs>();
  auto* cmd = bench.add_subcommand(
      "batch",
      "Library build throughput: the same library with 1, 2, 4, ... local worker processes sharing\n"
      "one folder (jobs per minute, speedup over one worker), split by leases or by shards; every\n"
      "library must be byte-identical to the first.");
  cmd->add_option("--jobs", args->jobs, "Jobs in the library (presets in turn)")->capture_default_str();
  cmd->add_option("--size", args->size, "Exemplar texels per side")->capture_default_str();
  cmd->add_option("--bands", args->bands, "SH bands (light = view)")->capture_default_str();
  cmd->add_option("--dirs", args->dirs, "Direction set (ubo2003, ubo2014 or a file)")->capture_default_str();
  cmd->add_option("--workers", args->workers, "Worker counts")->delimiter(',')->capture_default_str();
  cmd->add_option("--modes", args->modes, "leases, shards or both")->delimiter(',')->capture_default_str();
  cmd->add_option("--threads", args->threads, "OpenMP threads per worker")->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for batch.csv / batch.json and the libraries (batch/)")
      ->capture_default_str();
  cmd->callback([args, &global, &action] { action = [args, &global] { runBenchBatch(*args, global); }; });
}

}  // namespace btf::app
