#pragma once
// One worker of `btftile batch`: runs the steps of its jobs into a library
// folder that other workers, on this machine or others, may share
// (batch_library.h). Each step runs under a lease (engine/util/file_lease.h):
// a step another worker holds is passed over and come back to, a stale lease
// is taken over, and a step is published only after its lease is confirmed.
// So any number of workers, sharded or not, started and killed in any order,
// finish the library with the bytes one worker alone would have made.
//
// A worker stops by itself with exit status 75 when it finds it lost a lease
// it held (it stalled past the lease's expiry and another worker took over),
// so that no step runs twice at once. On SIGTERM, SIGINT or SIGHUP (scancel,
// preemption, pod deletion, Ctrl-C) it gives back the lease it holds and
// exits with 128 + the signal number; after SIGKILL its lease goes stale.
#include "apps/btftile/batch_jobs.h"
#include "engine/util/table.h"

#include <filesystem>
#include <string>
#include <vector>

namespace btf::app {

struct WorkerOptions {
  std::filesystem::path library;  // absolute
  std::string device = "auto";    // cpu, gpu, auto
  bool force = false;             // redo steps finished before this worker started
  bool dryRun = false;            // say what would run, take no lease
  bool quiet = false;
  double leaseSeconds = 60;       // lease lifetime; renewed every sixth of it
  std::string eventsFile;         // "" or a file to append one JSON line per lease event
};

struct WorkerReport {
  int stepsRun = 0;
  int stepsSkipped = 0;
  std::vector<std::string> failures;  // "job: step: error"
  Table summary{{"job", "steps run", "steps skipped", "seconds", "result"}};
};

// Runs until every job of `jobs` is done or failed (a failure does not stop
// the other jobs). Steps another worker holds are waited for. Throws
// btf::Error when the library cannot be written.
WorkerReport runBatchWorker(const std::vector<const BatchJob*>& jobs, const WorkerOptions& options);

}  // namespace btf::app
