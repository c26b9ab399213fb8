#pragma once
// An expiring lease on a name in a folder that many machines share (NFS,
// CephFS, Lustre, a Kubernetes volume), so that workers which cannot talk to
// each other never do the same work at once, and the work of a worker that
// died is taken over once its lease runs out.
//
// Protocol (every step is one system call the file server does atomically):
// - Take: write the record into a file of a unique name, then link(2) it to
//   the lease name; the link fails if the name exists, so exactly one taker
//   wins, and the lease is never seen half-written. This is the exclusive
//   create that open(2) recommends over O_EXCL for NFS. On a file system
//   without hard links it falls back to open(O_CREAT | O_EXCL).
// - Renew: the holder rewrites its record in place every ttl/6 (one pwrite of
//   a fixed-size record, then fdatasync), moving the expiry to now + ttl.
//   Before each renewal it reads the lease name back: if the name holds
//   another token, the lease was taken over and the holder is told (onLost).
//   A holder that could not renew for ttl/2 (it was stopped, its file server
//   hung) gives the lease up rather than renew late.
// - Take over: a lease is stale once its expiry has passed on the taker's
//   clock, or at once when its holder ran on the taker's host and has ended
//   (process_identity.h). The taker renames the stale file to a name of its
//   own; of two takers only one rename finds the file. The winner then
//   compares the moved bytes with the bytes it judged stale: equal, it deletes
//   them and takes the lease as above; different (the holder renewed in
//   between), it links them back and leaves the lease alone.
// - Release: the holder deletes the lease name if it still holds its token.
//
// Assumed of the shared folder: rename, link and exclusive create are atomic
// on the server; a file opened after another client closed it shows that
// client's writes (NFS close-to-open consistency). Assumed of the machines:
// their clocks agree to better than ttl/2 (NTP does this to milliseconds).
// With those, two holders overlap only if a holder stalls past its expiry and
// resumes before its next renewal check: at most ttl/6, and callers confirm()
// the lease right before they publish a result, so a stalled holder's result
// is refused. Wall-clock times are Unix seconds.
#include "engine/util/process_identity.h"

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace btf {

// What a lease file holds.
struct LeaseRecord {
  ProcessIdentity holder;
  std::string token;          // unique per acquisition
  double since = 0;           // when the holder took it
  double renewed = 0;
  double expires = 0;
  double ttlSeconds = 0;
  std::string tookOverFrom;   // holder name of the stale lease this one replaced, "" if none
  nlohmann::json about = nlohmann::json::object();  // the caller's fields (what the lease is for)

  nlohmann::json toJson() const;
  // Throws btf::Error naming `source` for a record that is not one.
  static LeaseRecord fromJson(const nlohmann::json& json, const std::string& source);
};

enum class LeaseState {
  kFree,        // no lease file
  kLive,        // held by a process that renews it
  kStale,       // expired, or its holder has ended: may be taken over
  kUnreadable,  // a file that is not a lease record yet (being created) or no longer
};
const char* leaseStateName(LeaseState state);

struct LeaseView {
  LeaseState state = LeaseState::kFree;
  std::optional<LeaseRecord> record;  // for kLive and kStale
  std::string why;                    // kStale: "expired 12 s ago" or "vm:812 has ended"; kUnreadable: the error
  std::string bytes;                  // the file's content, as judged
};

// Reads the lease file at `path` and judges it at the current time. An
// unreadable file older than `unreadableStaleSeconds` counts as stale.
LeaseView inspectLease(const std::filesystem::path& path, double unreadableStaleSeconds);

struct LeaseOptions {
  double ttlSeconds = 60;
  nlohmann::json about = nlohmann::json::object();
  // Called once, from the renewal thread, when the lease turns out to be lost
  // (taken over, deleted, or not renewable for ttl/2), with the reason. The
  // caller must stop the leased work; no callback means nothing is called.
  std::function<void(const std::string& why)> onLost;
};

// Unix time now, in seconds.
double wallClockSeconds();

class FileLease {
public:
  // Takes the lease named `path` (its folder must exist), taking over a stale
  // one. Returns null when another live process holds it, and then fills
  // `busy` (if given) with what the lease file shows. Throws btf::Error when
  // the folder cannot be written.
  static std::unique_ptr<FileLease> tryAcquire(const std::filesystem::path& path, LeaseOptions options,
                                               LeaseView* busy = nullptr);
  ~FileLease();  // release()
  FileLease(const FileLease&) = delete;
  FileLease& operator=(const FileLease&) = delete;

  // Renews now and checks that the lease is still this process's: call it
  // right before publishing the leased work. False when lost (onLost is not
  // called from here; the caller decides).
  bool confirm();
  // Stops renewing and deletes the lease file if it is still ours. Idempotent.
  void release();

  const LeaseRecord& record() const { return record_; }
  const std::filesystem::path& path() const { return path_; }
  // The stale lease this one took over, with why it was stale.
  const std::optional<LeaseView>& replaced() const { return replaced_; }

private:
  FileLease(std::filesystem::path path, LeaseOptions options, LeaseRecord record, int fd, std::size_t recordBytes);
  // One renewal under mutex_: "" when renewed, else why the lease is lost.
  std::string renewLocked();
  void renewalLoop();

  std::filesystem::path path_;
  LeaseOptions options_;
  LeaseRecord record_;
  std::optional<LeaseView> replaced_;
  int fd_ = -1;                // the lease file, kept open for in-place renewals
  std::size_t recordBytes_ = 0;  // fixed size of the record on disk
  double renewedSteady_ = 0;     // steady-clock time of the last renewal (immune to clock steps)
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool lost_ = false;
  bool released_ = false;
  std::thread renewer_;
};

}  // namespace btf
