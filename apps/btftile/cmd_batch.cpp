// btftile batch: many inputs → a library of tile sets, resumable, on one
// machine or many.
//
// Resuming. Every output is written under a staging name and renamed into
// place when complete, so a file under its final name is complete. After each
// step the job's manifest <name>.job.json (written atomically) records the
// spec and the finished steps; a later run skips a step whose output exists
// and whose manifest says it was made from the same spec. A run killed
// mid-step (crash, Ctrl-C, SIGKILL) leaves at most a staging file, which the
// next worker to take that step removes, and that step is redone.
//
// Many workers. Workers share the library folder; --shard (or a Slurm array
// or a Kubernetes Indexed Job) picks which jobs each one runs
// (batch_shard.h), and a lease per step keeps two workers off one step
// (batch_worker.h). --status reports the library from the folder alone
// (batch_status.h).
#include "apps/btftile/batch_jobs.h"
#include "apps/btftile/batch_shard.h"
#include "apps/btftile/batch_status.h"
#include "apps/btftile/batch_worker.h"
#include "apps/btftile/commands.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

namespace btf::app {
namespace {

struct BatchArgs {
  std::string jobFile;
  std::string library;  // overrides the file's
  std::string device = "auto";
  std::vector<std::string> only;  // job names
  std::string shard;              // "I/N"
  int shardCount = 0;             // the completions of a Kubernetes Indexed Job
  double leaseSeconds = 60;
  std::string events;
  bool force = false;
  bool dryRun = false;
  bool status = false;
  bool json = false;
};

void runBatch(const BatchArgs& args, const GlobalOptions& global) {
  Stopwatch clock;
  BatchFile batch = loadBatchFile(args.jobFile);
  if (!args.library.empty()) batch.library = std::filesystem::absolute(args.library).lexically_normal();
  for (const std::string& name : args.only)
    if (std::none_of(batch.jobs.begin(), batch.jobs.end(), [&](const BatchJob& j) { return j.name == name; }))
      fail("--only {}: no such job in {}", name, args.jobFile);
  const std::optional<Shard> shard = chooseShard(args.shard, args.shardCount, processEnvironment());
  std::vector<const BatchJob*> jobs;
  for (const BatchJob& job : batch.jobs)
    if ((args.only.empty() || std::find(args.only.begin(), args.only.end(), job.name) != args.only.end()) &&
        (!shard || shard->contains(job.name)))
      jobs.push_back(&job);

  if (args.status) {
    const BatchStatus status = batchStatus(jobs, batch.library, args.leaseSeconds);
    if (args.json) {
      fmt::print("{}\n", status.json().dump(2));
    } else {
      fmt::print("library {}{}\n{}", batch.library.string(), shard ? ", shard " + shard->text() : "",
                 status.table().toText());
      fmt::print("{}\n", status.summaryLine());
    }
    return;
  }

  std::filesystem::create_directories(batch.library);
  if (shard && !global.quiet) {
    std::string names;
    for (const BatchJob* job : jobs) names += (names.empty() ? "" : ", ") + job->name;
    fmt::print("batch: shard {} ({}): {} of {} jobs{}{}\n", shard->text(), shard->source, jobs.size(),
               batch.jobs.size(), jobs.empty() ? "" : ": ", names);
  }
  WorkerOptions options;
  options.library = batch.library;
  options.device = args.device;
  options.force = args.force;
  options.dryRun = args.dryRun;
  options.quiet = global.quiet;
  options.leaseSeconds = args.leaseSeconds;
  options.eventsFile = args.events;
  const WorkerReport report = runBatchWorker(jobs, options);
  if (!global.quiet) {
    fmt::print("{}", report.summary.toText());
    fmt::print("batch: {} jobs, {} steps run, {} skipped{}, library {} in {}\n", jobs.size(), report.stepsRun,
               report.stepsSkipped, report.failures.empty() ? "" : fmt::format(", {} failed", report.failures.size()),
               batch.library.string(), btf::formatSeconds(clock.seconds()));
  }
  if (!report.failures.empty()) {
    std::string list;
    for (const std::string& f : report.failures) list += "\n  " + f;
    fail("{} of {} jobs failed (the others finished; run again to retry):{}", report.failures.size(), jobs.size(),
         list);
  }
}

}  // namespace

void addBatchCommand(CLI::App& app, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BatchArgs>();
  auto* cmd = app.add_subcommand(
      "batch",
      "Run gen/compress/synth for every job of a JSON job file into a library folder.\n"
      "Resumable: finished outputs are skipped, so after a crash or Ctrl-C just run it again;\n"
      "outputs are written atomically, never half-written. Job file format:\n\n"
      "  {\"library\": \"library\",\n"
      "   \"defaults\": {\"size\": 128, \"light_bands\": 5, \"view_bands\": 5},\n"
      "   \"jobs\": [{\"name\": \"wrinkles\", \"preset\": \"wrinkles\"},\n"
      "            {\"name\": \"leather\", \"input\": \"scans/leather/\"}]}\n\n"
      "Settings (defaults in brackets): size [128], dirs [ubo2003], seed [1], samples [u8],\n"
      "params [{}] (gen); light_bands [5], view_bands [5], fit [cls], bits [8] (compress);\n"
      "set [surface96], method [four-step], tile_size [64], edge_height [16], colours [2],\n"
      "synth_seed [1], rank [32] (synth). Paths are relative to the job file.\n\n"
      "Many workers (processes or machines) may share one library folder: each step runs under\n"
      "a lease in <library>/.leases, so no step runs twice at once and a dead worker's step is\n"
      "taken over when its lease expires. A worker runs the jobs of its shard: --shard I/N, or in\n"
      "a Slurm job array the array task's, or in a Kubernetes Indexed Job JOB_COMPLETION_INDEX\n"
      "of --shard-count N; otherwise every job. Exit status: 0 all done, 1 a job failed,\n"
      "75 a lease was lost (the worker stalled; run it again), 128+N on signal N.\n"
      "See docs/cluster.md for Slurm and Kubernetes.");
  cmd->add_option("jobs", args->jobFile, "Job file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--library", args->library, "Output folder (overrides the job file's \"library\")");
  cmd->add_option("--device", args->device, "cpu, gpu or auto (the GPU path when a Vulkan device is present)")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}))
      ->capture_default_str();
  cmd->add_option("--only", args->only, "Run only these jobs (repeatable)");
  cmd->add_option("--shard", args->shard,
                  "Run shard I of N (0 ≤ I < N): the jobs whose name hashes to I (FNV-1a mod N)");
  cmd->add_option("--shard-count", args->shardCount,
                  "Number of shards when the index comes from JOB_COMPLETION_INDEX (a Kubernetes Indexed\n"
                  "Job's completions)");
  cmd->add_option("--lease-seconds", args->leaseSeconds,
                  "Lease lifetime: a dead worker's step is taken over this long after its last renewal\n"
                  "(at once on the same host); renewed every sixth of it; clocks must agree to half of it")
      ->check(CLI::Range(1.0, 86400.0))
      ->capture_default_str();
  cmd->add_option("--events", args->events, "Append one JSON line per lease event (take, take over, finish, ...)"
                                            " to this file");
  cmd->add_flag("--force", args->force, "Redo every step finished before this worker started");
  cmd->add_flag("--dry-run", args->dryRun, "List what would run, run nothing");
  cmd->add_flag("--status", args->status,
                "Report per job and step: done, running (holder, since), stale lease, failed (error) or\n"
                "pending, and a summary line; runs nothing");
  cmd->add_flag("--json", args->json, "With --status: print JSON for scripts")->needs("--status");
  cmd->callback([args, &global, &action] { action = [args, &global] { runBatch(*args, global); }; });
}

}  // namespace btf::app
