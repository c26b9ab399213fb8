#pragma once
// `btftile batch --status`: where a library build stands, read from the
// library folder alone (manifests, outputs, leases), so it works from any
// machine that mounts the folder, while workers run or after they died.
//
// Per job and step, one of:
//   done      the manifest lists it for the job's current spec and the output exists
//   running   a live lease: holder, since when, until when
//   stale     a lease whose holder ended or stopped renewing it; the next
//             worker to reach the step takes it over
//   failed    the last run of the step failed: the error
//   pending   none of these (not started, waiting for an earlier step, or the
//             spec changed since the output was made)
#include "apps/btftile/batch_jobs.h"
#include "engine/util/table.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace btf::app {

struct StepStatus {
  std::string job;
  std::string step;
  std::string state;         // done, running, stale, failed, pending
  std::string holder;        // running/stale: the lease holder; done: who made it; failed: who failed
  double since = 0;          // running/stale: lease taken; done: finished; failed: when (Unix seconds)
  double expires = 0;        // running/stale: lease expiry
  double seconds = 0;        // done: how long the step ran
  std::string tookOverFrom;  // the stale lease's holder this step's worker replaced
  std::string detail;        // why stale, the error, or why pending
};

struct BatchStatus {
  std::filesystem::path library;
  std::vector<StepStatus> steps;  // job by job, steps in order

  // Steps per state, and jobs per state (a job is failed if a step is, else
  // running if a step is running or stale, else done if all are, else pending).
  std::map<std::string, int> stepCounts() const;
  std::vector<std::pair<std::string, std::string>> jobStates() const;  // (job, state), in order
  std::map<std::string, int> jobCounts() const;
  // "6 jobs: 2 done, 1 running, 0 failed, 3 pending; 18 steps: 10 done, ..."
  std::string summaryLine() const;
  Table table() const;         // job, step, state, holder, since, detail
  nlohmann::json json() const;  // {"library", "jobs": [{"name", "state", "steps": [...]}], "summary"}
};

// `leaseSeconds` judges unreadable lease files (older than it: stale).
BatchStatus batchStatus(const std::vector<const BatchJob*>& jobs, const std::filesystem::path& library,
                        double leaseSeconds);

}  // namespace btf::app
