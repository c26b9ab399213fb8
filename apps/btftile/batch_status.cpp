#include "apps/btftile/batch_status.h"

#include "apps/btftile/batch_library.h"
#include "apps/btftile/batch_steps.h"
#include "engine/util/file_lease.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <ctime>

namespace btf::app {
namespace {

const char* const kStates[] = {"done", "running", "stale", "failed", "pending"};

std::string localTime(double unixSeconds) {
  if (unixSeconds <= 0) return "";
  const std::time_t t = static_cast<std::time_t>(unixSeconds);
  std::tm local{};
  ::localtime_r(&t, &local);
  return fmt::format("{:%Y-%m-%d %H:%M:%S}", local);
}

StepStatus stepStatus(const BatchJob& job, const BatchStep& step, const JobManifest& manifest,
                      const std::string& manifestProblem, const std::filesystem::path& library, double leaseSeconds,
                      const std::string& previousState) {
  StepStatus s;
  s.job = job.name;
  s.step = step.name;
  const LeaseView lease = inspectLease(leasePath(library, job.name, step.name), leaseSeconds);
  const bool sameSpec = manifest.spec == job.spec;
  const bool done = sameSpec && manifest.lists(step.name) && std::filesystem::exists(step.output);
  if (lease.state != LeaseState::kFree) {
    s.state = lease.state == LeaseState::kStale ? "stale" : "running";
    if (lease.record) {
      s.holder = lease.record->holder.name();
      s.since = lease.record->since;
      s.expires = lease.record->expires;
      s.tookOverFrom = lease.record->tookOverFrom;
    }
    if (lease.state == LeaseState::kStale)
      s.detail = lease.why + (done ? "; the step had finished" : "; the next worker takes it over");
    else if (lease.state == LeaseState::kUnreadable)
      s.detail = "lease being written";
    else
      s.detail = "lease until " + localTime(s.expires).substr(11);
    if (!s.tookOverFrom.empty()) s.detail += "; took over from " + s.tookOverFrom;
    return s;
  }
  if (done) {
    s.state = "done";
    if (const auto it = manifest.steps.find(step.name); it != manifest.steps.end()) {
      s.holder = it->second.by;
      s.since = it->second.finished;
      s.seconds = it->second.seconds;
      s.tookOverFrom = it->second.tookOverFrom;
      s.detail = fmt::format("{:.1f} s", s.seconds);
      if (!s.tookOverFrom.empty()) s.detail += "; took over from " + s.tookOverFrom;
    }
    return s;
  }
  if (sameSpec && manifest.failure && manifest.failure->step == step.name) {
    s.state = "failed";
    s.holder = manifest.failure->by;
    s.since = manifest.failure->at;
    s.detail = manifest.failure->error;
    return s;
  }
  s.state = "pending";
  if (!manifestProblem.empty())
    s.detail = "manifest unreadable: " + manifestProblem;
  else if (!manifest.spec.is_null() && !sameSpec)
    s.detail = "the job's settings changed";
  else if (sameSpec && manifest.lists(step.name))
    s.detail = "output missing: " + step.output.filename().string();
  else if (!previousState.empty() && previousState != "done")
    s.detail = "after the step before it";
  return s;
}

}  // namespace

BatchStatus batchStatus(const std::vector<const BatchJob*>& jobs, const std::filesystem::path& library,
                        double leaseSeconds) {
  BatchStatus status;
  status.library = library;
  for (const BatchJob* job : jobs) {
    std::string problem;
    const JobManifest manifest = JobManifest::read(manifestPath(library, job->name), &problem);
    std::string previous;
    for (const BatchStep& step : batchSteps(*job, library, "cpu", GlobalOptions{true})) {
      status.steps.push_back(stepStatus(*job, step, manifest, problem, library, leaseSeconds, previous));
      previous = status.steps.back().state;
    }
  }
  return status;
}

std::map<std::string, int> BatchStatus::stepCounts() const {
  std::map<std::string, int> counts;
  for (const char* state : kStates) counts[state] = 0;
  for (const StepStatus& s : steps) ++counts[s.state];
  return counts;
}

std::vector<std::pair<std::string, std::string>> BatchStatus::jobStates() const {
  std::vector<std::pair<std::string, std::string>> states;
  for (std::size_t i = 0; i < steps.size();) {
    bool failed = false, running = false, done = true;
    std::size_t end = i;
    for (; end < steps.size() && steps[end].job == steps[i].job; ++end) {
      failed |= steps[end].state == "failed";
      running |= steps[end].state == "running" || steps[end].state == "stale";
      done &= steps[end].state == "done";
    }
    states.emplace_back(steps[i].job, failed ? "failed" : running ? "running" : done ? "done" : "pending");
    i = end;
  }
  return states;
}

std::map<std::string, int> BatchStatus::jobCounts() const {
  std::map<std::string, int> counts;
  for (const char* state : kStates)
    if (std::string(state) != "stale") counts[state] = 0;
  for (const auto& [job, state] : jobStates()) ++counts[state];
  return counts;
}

std::string BatchStatus::summaryLine() const {
  const auto jobs = jobCounts();
  const auto stepsBy = stepCounts();
  int jobTotal = 0;
  for (const auto& [state, n] : jobs) jobTotal += n;
  return fmt::format(
      "{} jobs: {} done, {} running, {} failed, {} pending; "
      "{} steps: {} done, {} running, {} stale lease{}, {} failed, {} pending",
      jobTotal, jobs.at("done"), jobs.at("running"), jobs.at("failed"), jobs.at("pending"), steps.size(),
      stepsBy.at("done"), stepsBy.at("running"), stepsBy.at("stale"), stepsBy.at("stale") == 1 ? "" : "s",
      stepsBy.at("failed"), stepsBy.at("pending"));
}

Table BatchStatus::table() const {
  Table table({"job", "step", "state", "holder", "since", "detail"});
  for (const StepStatus& s : steps)
    table.addRow({s.job, s.step, s.state == "stale" ? std::string("stale lease") : s.state, s.holder,
                  localTime(s.since), s.detail});
  return table;
}

nlohmann::json BatchStatus::json() const {
  nlohmann::json jobs = nlohmann::json::array();
  for (const StepStatus& s : steps) {
    if (jobs.empty() || jobs.back()["name"] != s.job)
      jobs.push_back({{"name", s.job}, {"steps", nlohmann::json::array()}});
    jobs.back()["steps"].push_back({{"step", s.step},
                                    {"state", s.state},
                                    {"holder", s.holder},
                                    {"since", s.since},
                                    {"expires", s.expires},
                                    {"seconds", s.seconds},
                                    {"took_over_from", s.tookOverFrom},
                                    {"detail", s.detail}});
  }
  const auto states = jobStates();
  for (std::size_t j = 0; j < jobs.size(); ++j) jobs[j]["state"] = states[j].second;
  return {{"library", library.string()},
          {"jobs", jobs},
          {"summary", {{"jobs", jobCounts()}, {"steps", stepCounts()}, {"text", summaryLine()}}}};
}

}  // namespace btf::app
