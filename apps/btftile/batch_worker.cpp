#include "apps/btftile/batch_worker.h"

#include "apps/btftile/batch_library.h"
#include "apps/btftile/batch_steps.h"
#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/file_lease.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <mutex>
#include <optional>
#include <thread>

namespace btf::app {
namespace {

constexpr int kLostLeaseExit = 75;  // EX_TEMPFAIL: run the worker again

// "15:04:05" in local time.
std::string clockTime(double unixSeconds) {
  const std::time_t t = static_cast<std::time_t>(unixSeconds);
  std::tm local{};
  ::localtime_r(&t, &local);
  return fmt::format("{:%H:%M:%S}", local);
}

// Lines go to logs (Slurm's, a pod's) that people read while the worker
// runs: flushed at once, with what the steps printed before them.
template <typename... Args>
void printLine(fmt::format_string<Args...> format, Args&&... args) {
  fmt::print(format, std::forward<Args>(args)...);
  std::fflush(stdout);
}

// The --events file: one JSON object per line, appended with one write(2)
// each, so a killed worker leaves whole lines. One file per worker on shared
// folders (appends from several NFS clients to one file interleave badly).
class EventLog {
public:
  EventLog(const std::string& path, std::string worker) : worker_(std::move(worker)) {
    if (path.empty()) return;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("--events {}: {}", path, std::strerror(errno));
  }
  ~EventLog() {
    if (fd_ >= 0) ::close(fd_);
  }
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  void write(const char* event, const std::string& job, const std::string& step, nlohmann::json extra = {}) {
    if (fd_ < 0) return;
    nlohmann::json line = {{"t", wallClockSeconds()}, {"worker", worker_}, {"event", event}, {"job", job},
                           {"step", step}};
    if (extra.is_object()) line.update(extra);
    const std::string text = line.dump() + "\n";
    std::lock_guard lock(mutex_);
    [[maybe_unused]] const ssize_t written = ::write(fd_, text.data(), text.size());
  }

private:
  std::string worker_;
  int fd_ = -1;
  std::mutex mutex_;
};

// Flushes what was printed and ends the process at once, from any thread:
// the step running on the main thread cannot be cancelled, and must not be
// published or run on.
[[noreturn]] void exitNow(int status) {
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(status);
}

// SIGTERM, SIGINT and SIGHUP are blocked in every thread (the step's threads
// start later and inherit the mask) and awaited on a thread of their own,
// which gives back the held lease before the process ends, so another worker
// can take the step over at once instead of after the lease expires.
class InterruptGuard {
public:
  InterruptGuard(EventLog& events, bool quiet) : events_(events), quiet_(quiet) {
    sigemptyset(&signals_);
    for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&signals_, s);
    pthread_sigmask(SIG_BLOCK, &signals_, &previous_);
    watcher_ = std::thread([this] { watch(); });
  }
  ~InterruptGuard() {
    stop_ = true;
    watcher_.join();
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);  // a signal that came meanwhile now ends the process
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The lease to give back on a signal; null before the lease object goes away.
  void hold(FileLease* lease, std::string job = {}, std::string step = {}) {
    std::lock_guard lock(mutex_);
    lease_ = lease;
    job_ = std::move(job);
    step_ = std::move(step);
  }

private:
  void watch() {
    const timespec tick{0, 200'000'000};
    while (!stop_) {
      const int signal = sigtimedwait(&signals_, nullptr, &tick);
      if (signal <= 0) continue;
      std::lock_guard lock(mutex_);
      std::string gaveBack;
      if (lease_) {
        lease_->release();
        events_.write("interrupted", job_, step_, {{"signal", signal}});
        gaveBack = fmt::format("gave back the lease of {}, step {}; ", job_, step_);
      }
      if (!quiet_) fmt::print(stderr, "batch: {} received; {}stopping\n", strsignal(signal), gaveBack);
      exitNow(128 + signal);
    }
  }

  EventLog& events_;
  bool quiet_;
  sigset_t signals_{}, previous_{};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  FileLease* lease_ = nullptr;
  std::string job_, step_;
  std::thread watcher_;
};

struct JobRun {
  const BatchJob* job = nullptr;
  std::vector<BatchStep> steps;
  std::vector<bool> counted;  // step already counted in the progress and summary
  int ran = 0, skipped = 0;
  double seconds = 0;
  bool finished = false;
  std::string result;
  std::string lastWait;  // what the last "waiting" line said, printed once
};

enum class Advance { kFinished, kBusy };

class Worker {
public:
  Worker(const std::vector<const BatchJob*>& jobs, const WorkerOptions& options)
      : options_(options), me_(ProcessIdentity::self().name()), events_(options.eventsFile, me_),
        runStart_(wallClockSeconds()) {
    const GlobalOptions stepOptions{options.quiet};
    std::size_t totalSteps = 0;
    for (const BatchJob* job : jobs) {
      JobRun run;
      run.job = job;
      run.steps = batchSteps(*job, options.library, options.device, stepOptions);
      run.counted.assign(run.steps.size(), false);
      totalSteps += run.steps.size();
      runs_.push_back(std::move(run));
    }
    progress_.emplace("batch", totalSteps, options.quiet || options.dryRun);
  }

  WorkerReport run() {
    std::filesystem::create_directories(leaseFolder(options_.library));
    std::optional<InterruptGuard> guard;
    if (!options_.dryRun) guard.emplace(events_, options_.quiet);
    guard_ = guard ? &*guard : nullptr;
    // Poll for steps other workers hold often enough to take a stale lease
    // over soon after it expires, rarely enough to cost nothing.
    const double poll = std::clamp(options_.leaseSeconds / 12, 0.1, 2.0);
    for (;;) {
      bool waiting = false;
      for (std::size_t j = 0; j < runs_.size(); ++j)
        if (!runs_[j].finished && advance(j) == Advance::kBusy) waiting = true;
      if (!waiting) break;
      std::this_thread::sleep_for(std::chrono::duration<double>(poll));
    }
    progress_->finish();
    guard_ = nullptr;
    WorkerReport report = std::move(report_);
    for (const JobRun& run : runs_)
      report.summary.addRow({run.job->name, static_cast<long long>(run.ran), static_cast<long long>(run.skipped),
                             run.seconds, run.result});
    return report;
  }

private:
  std::string tag(std::size_t j, const BatchStep& step) const {
    return fmt::format("[{}/{}] {}: {}", j + 1, runs_.size(), runs_[j].job->name, step.name);
  }

  bool upToDate(const JobManifest& manifest, const JobRun& run, const BatchStep& step) const {
    if (manifest.spec != run.job->spec || !manifest.lists(step.name) || !std::filesystem::exists(step.output))
      return false;
    if (!options_.force) return true;
    const auto record = manifest.steps.find(step.name);
    return record != manifest.steps.end() && record->second.finished >= runStart_;  // made by this run's workers
  }

  void count(JobRun& run, std::size_t k, bool ran) {
    if (run.counted[k]) return;
    run.counted[k] = true;
    (ran ? run.ran : run.skipped) += 1;
    (ran ? report_.stepsRun : report_.stepsSkipped) += 1;
    progress_->advance();
  }

  void finish(JobRun& run, std::string result) {
    run.finished = true;
    run.result = std::move(result);
    for (std::size_t k = 0; k < run.steps.size(); ++k)
      if (!run.counted[k]) {
        run.counted[k] = true;
        progress_->advance();
      }
  }

  void failed(JobRun& run, const BatchStep& step, const std::string& error, const std::string& by) {
    report_.failures.push_back(fmt::format("{}: {}: {}", run.job->name, step.name, error));
    finish(run, by == me_ ? "failed at " + step.name : fmt::format("failed at {} (on {})", step.name, by));
  }

  [[noreturn]] void lost(const BatchJob& job, const BatchStep& step, const std::string& why) {
    events_.write("lost", job.name, step.name, {{"why", why}});
    fmt::print(stderr,
               "batch: job \"{}\", step {}: lost its lease: {}. Stopping this worker so that the step never runs "
               "twice at once; run it again to go on.\n",
               job.name, step.name, why);
    exitNow(kLostLeaseExit);
  }

  // Runs the job's steps from the first unfinished one until it is done,
  // failed, or at a step another worker holds.
  Advance advance(std::size_t j) {
    JobRun& run = runs_[j];
    const BatchJob& job = *run.job;
    const std::filesystem::path manifestFile = manifestPath(options_.library, job.name);
    for (std::size_t k = 0; k < run.steps.size(); ++k) {
      const BatchStep& step = run.steps[k];
      const JobManifest seen = JobManifest::read(manifestFile);
      if (upToDate(seen, run, step)) {
        if (!run.counted[k] && !options_.quiet) printLine("batch {} — up to date, skipped\n", tag(j, step));
        if (!run.counted[k] && !options_.dryRun) clearStaleLease(j, step);
        count(run, k, false);
        continue;
      }
      if (seen.failure && seen.failure->step == step.name && seen.failure->at >= runStart_ &&
          seen.spec == job.spec) {  // failed during this run (by another worker): not retried until the next run
        failed(run, step, seen.failure->error, seen.failure->by);
        return Advance::kFinished;
      }
      if (options_.dryRun) {
        const LeaseView lease = inspectLease(leasePath(options_.library, job.name, step.name), options_.leaseSeconds);
        const std::string holder = lease.record ? lease.record->holder.name() : "";
        if (lease.state == LeaseState::kLive)
          printLine("batch {} — running on {}\n", tag(j, step), holder);
        else
          printLine("batch {} — would run → {}\n", tag(j, step), step.output.string());
        count(run, k, true);
        continue;
      }
      if (!runStep(j, k)) return Advance::kBusy;
      if (run.finished) return Advance::kFinished;
    }
    finish(run, "done");
    return Advance::kFinished;
  }

  // A worker killed after recording its step but before giving back the
  // lease leaves a stale lease on a finished step; nobody would take it over.
  void clearStaleLease(std::size_t j, const BatchStep& step) {
    const std::filesystem::path path = leasePath(options_.library, runs_[j].job->name, step.name);
    if (inspectLease(path, options_.leaseSeconds).state != LeaseState::kStale) return;
    LeaseOptions leaseOptions;
    leaseOptions.ttlSeconds = options_.leaseSeconds;
    std::unique_ptr<FileLease> lease = FileLease::tryAcquire(path, leaseOptions);
    if (!lease || !lease->replaced()) return;
    if (!options_.quiet)
      printLine("batch {} — removed the stale lease of {} ({})\n", tag(j, step), lease->record().tookOverFrom,
                 lease->replaced()->why);
  }

  // One step under its lease: false when another worker holds it.
  bool runStep(std::size_t j, std::size_t k) {
    JobRun& run = runs_[j];
    const BatchJob& job = *run.job;
    const BatchStep& step = run.steps[k];
    LeaseOptions leaseOptions;
    leaseOptions.ttlSeconds = options_.leaseSeconds;
    leaseOptions.about = {{"job", job.name}, {"step", step.name}};
    leaseOptions.onLost = [this, &job, &step](const std::string& why) { lost(job, step, why); };
    LeaseView busy;
    std::unique_ptr<FileLease> lease =
        FileLease::tryAcquire(leasePath(options_.library, job.name, step.name), leaseOptions, &busy);
    if (!lease) {
      const std::string holder = busy.record ? busy.record->holder.name() : "another worker";
      const std::string wait = busy.record ? fmt::format("running on {} since {}, waiting", holder,
                                                         clockTime(busy.record->since))
                                           : fmt::format("lease being written ({}), waiting", busy.why);
      if (wait != run.lastWait && !options_.quiet) printLine("batch {} — {}\n", tag(j, step), wait);
      run.lastWait = wait;
      return false;
    }
    // The interrupt guard forgets the lease before it is released or freed,
    // on every path out of here (exceptions included).
    struct Held {
      InterruptGuard& guard;
      FileLease& lease;
      ~Held() { giveBack(); }
      void giveBack() {
        guard.hold(nullptr);
        lease.release();
      }
    } held{*guard_, *lease};
    guard_->hold(lease.get(), job.name, step.name);
    auto giveBack = [&held] { held.giveBack(); };
    const std::filesystem::path manifestFile = manifestPath(options_.library, job.name);
    JobManifest manifest = JobManifest::read(manifestFile);
    if (upToDate(manifest, run, step)) {  // finished by the worker that held the lease before
      giveBack();
      if (!options_.quiet) printLine("batch {} — done by another worker\n", tag(j, step));
      count(run, k, false);
      return true;
    }
    for (const std::string& name : removeLeftovers(options_.library, job.name, step.name))
      if (!options_.quiet) printLine("batch: removed {} (left by an interrupted run)\n", name);
    std::string tookOverFrom;
    if (const auto& replaced = lease->replaced()) {
      tookOverFrom = lease->record().tookOverFrom;
      events_.write("takeover", job.name, step.name, {{"from", tookOverFrom}, {"why", replaced->why}});
      if (!options_.quiet)
        printLine("batch {} — took over the stale lease of {} ({})\n", tag(j, step), tookOverFrom, replaced->why);
    }
    if (!options_.quiet) printLine("batch {} → {}\n", tag(j, step), step.output.string());
    const JobManifest before = manifest;
    manifest.prepareFor(step.name, job.spec);
    if (manifest.done != before.done || manifest.spec != before.spec) manifest.write(manifestFile);
    events_.write("start", job.name, step.name);
    const std::filesystem::path staging = stagingPath(step.output, job.name, step.name, lease->record().token);
    Stopwatch clock;
    try {
      step.run(staging);
    } catch (const Error& e) {
      std::error_code ignored;
      std::filesystem::remove(staging, ignored);
      manifest.recordFailure({step.name, e.what(), me_, wallClockSeconds()});
      manifest.write(manifestFile);
      events_.write("fail", job.name, step.name, {{"error", e.what()}});
      fmt::print(stderr, "batch {} failed: {}\n", tag(j, step), e.what());
      giveBack();
      run.seconds += clock.seconds();
      failed(run, step, e.what(), me_);
      return true;
    }
    if (!lease->confirm()) lost(job, step, "it was not this worker's any more when the step finished");
    commitTempFile(staging, step.output);
    manifest.recordDone(step.name, {wallClockSeconds(), clock.seconds(), me_, tookOverFrom});
    manifest.write(manifestFile);
    events_.write("finish", job.name, step.name, {{"seconds", clock.seconds()}});
    giveBack();
    run.seconds += clock.seconds();
    count(run, k, true);
    return true;
  }

  WorkerOptions options_;
  std::string me_;
  EventLog events_;
  double runStart_;
  std::vector<JobRun> runs_;
  std::optional<Progress> progress_;
  InterruptGuard* guard_ = nullptr;
  WorkerReport report_;
};

}  // namespace

WorkerReport runBatchWorker(const std::vector<const BatchJob*>& jobs, const WorkerOptions& options) {
  Worker worker(jobs, options);
  return worker.run();
}

}  // namespace btf::app
