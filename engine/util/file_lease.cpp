#include "engine/util/file_lease.h"

#include "engine/util/error.h"
#include "engine/util/json_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>

namespace btf {
namespace {

// Records are padded to a multiple of this, with room for the renewals'
// longer numbers, so a renewal is one pwrite that never changes the size.
constexpr std::size_t kRecordQuantum = 512;
constexpr std::size_t kRecordSlack = 256;
// Leftovers of takers that died between two system calls are removed once
// this many lease lifetimes old (nobody is about to use them).
constexpr double kLeftoverLifetimes = 10;

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string newToken() {
  // Uniqueness, not reproducibility: a token names one acquisition and never
  // reaches an output.
  std::random_device device;
  const std::uint64_t high = device(), low = device();
  return fmt::format("{:016x}", (high << 32) ^ low);
}

// The whole file; 0 or the errno of the failure (ENOENT: no such file).
int readWhole(const std::filesystem::path& path, std::string& bytes) {
  bytes.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  char buffer[4096];
  ssize_t n = 0;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0) bytes.append(buffer, static_cast<std::size_t>(n));
  const int error = n < 0 ? errno : 0;
  ::close(fd);
  return error;
}

bool writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return ::fdatasync(fd) == 0;
}

std::string encode(const LeaseRecord& record, std::size_t bytes) {
  std::string text = record.toJson().dump();
  if (text.size() + 1 > bytes)
    fail("internal error: lease record of {} bytes exceeds its {} bytes", text.size(), bytes);
  text.resize(bytes - 1, ' ');
  text.push_back('\n');
  return text;
}

std::size_t recordSize(const LeaseRecord& record) {
  const std::size_t text = record.toJson().dump().size() + kRecordSlack;
  return (text + kRecordQuantum - 1) / kRecordQuantum * kRecordQuantum;
}

LeaseRecord parseRecord(const std::string& bytes, const std::filesystem::path& path) {
  return LeaseRecord::fromJson(parseJson(bytes, path.string()), path.string());
}

std::filesystem::path sibling(const std::filesystem::path& path, const std::string& suffix) {
  return path.parent_path() / ("." + path.filename().string() + suffix);
}

enum class Created { kYes, kExists };

// The exclusive create of the protocol (file_lease.h); `fd` is the lease file
// on success.
Created createExclusive(const std::filesystem::path& path, const std::string& content, const std::string& token,
                        int& fd) {
  const std::filesystem::path temp = sibling(path, "." + token + ".new");
  fd = ::open(temp.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create a lease in {}: {}", path.parent_path().string(), std::strerror(errno));
  if (!writeAll(fd, content)) {
    const int error = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    fail("cannot write {}: {}", temp.string(), std::strerror(error));
  }
  const int linked = ::link(temp.c_str(), path.c_str());
  const int error = errno;
  struct stat status {};
  // Over NFS a link whose reply was lost reports an error although it was
  // made; the link count tells.
  const bool made = linked == 0 || (::fstat(fd, &status) == 0 && status.st_nlink == 2);
  ::unlink(temp.c_str());
  if (made) return Created::kYes;
  ::close(fd);
  fd = -1;
  if (error == EEXIST) return Created::kExists;
  if (error != EPERM && error != ENOTSUP && error != EOPNOTSUPP && error != ENOSYS)
    fail("cannot create the lease {}: {}", path.string(), std::strerror(error));
  // No hard links on this file system: exclusive create, then the content
  // (a reader may briefly see an empty file: "unreadable", not stale).
  fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return Created::kExists;
    fail("cannot create the lease {}: {}", path.string(), std::strerror(errno));
  }
  if (!writeAll(fd, content)) fail("cannot write the lease {}: {}", path.string(), std::strerror(errno));
  return Created::kYes;
}

// The takeover of the protocol: true when the stale lease `seen` is gone and
// the name is free to take.
bool takeOver(const std::filesystem::path& path, const LeaseView& seen, const std::string& token) {
  const std::filesystem::path moved = sibling(path, ".takeover-" + token);
  if (::rename(path.c_str(), moved.c_str()) != 0) return false;  // another taker was first
  std::string bytes;
  readWhole(moved, bytes);
  if (bytes == seen.bytes) {
    ::unlink(moved.c_str());
    return true;
  }
  // Renewed between our look and the rename: put it back. Should a new lease
  // have appeared meanwhile, the displaced holder sees so at its next renewal.
  if (::link(moved.c_str(), path.c_str()) != 0 && errno != EEXIST && !std::filesystem::exists(path))
    ::rename(moved.c_str(), path.c_str());
  ::unlink(moved.c_str());
  return false;
}

void removeLeftovers(const std::filesystem::path& path, double ttlSeconds) {
  const std::string prefix = "." + path.filename().string() + ".";
  const double now = wallClockSeconds();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(path.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(prefix) || (!name.ends_with(".new") && name.find(".takeover-") == std::string::npos))
      continue;
    struct stat status {};
    if (::stat(entry.path().c_str(), &status) == 0 &&
        now - static_cast<double>(status.st_mtime) > kLeftoverLifetimes * ttlSeconds)
      ::unlink(entry.path().c_str());
  }
}

}  // namespace

double wallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

const char* leaseStateName(LeaseState state) {
  switch (state) {
    case LeaseState::kFree: return "free";
    case LeaseState::kLive: return "live";
    case LeaseState::kStale: return "stale";
    case LeaseState::kUnreadable: return "unreadable";
  }
  return "?";
}

nlohmann::json LeaseRecord::toJson() const {
  return {{"format", "btftile-lease"}, {"version", 1},         {"holder", holder.toJson()},
          {"holder_name", holder.name()}, {"token", token},    {"since", since},
          {"renewed", renewed},           {"expires", expires}, {"ttl_seconds", ttlSeconds},
          {"took_over_from", tookOverFrom}, {"about", about}};
}

LeaseRecord LeaseRecord::fromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object() || json.value("format", "") != "btftile-lease")
    fail("{}: not a btftile lease record", source);
  LeaseRecord record;
  try {
    record.holder = ProcessIdentity::fromJson(json.at("holder"), source);
    record.token = json.at("token").get<std::string>();
    record.since = json.at("since").get<double>();
    record.renewed = json.at("renewed").get<double>();
    record.expires = json.at("expires").get<double>();
    record.ttlSeconds = json.at("ttl_seconds").get<double>();
    record.tookOverFrom = json.at("took_over_from").get<std::string>();
    record.about = json.at("about");
  } catch (const nlohmann::json::exception& e) {
    fail("{}: lease record: {}", source, e.what());
  }
  return record;
}

LeaseView inspectLease(const std::filesystem::path& path, double unreadableStaleSeconds) {
  LeaseView view;
  // A file caught between its exclusive create and its content (the no-link
  // fallback) reads as empty; look again shortly before calling it unreadable.
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const int error = readWhole(path, view.bytes);
    if (error == ENOENT) return LeaseView{};
    if (error != 0) {
      view.why = fmt::format("{}: {}", path.string(), std::strerror(error));
      continue;
    }
    try {
      view.record = parseRecord(view.bytes, path);
      break;
    } catch (const Error& e) {
      view.why = e.what();
    }
  }
  const double now = wallClockSeconds();
  if (!view.record) {
    view.state = LeaseState::kUnreadable;
    struct stat status {};
    if (::stat(path.c_str(), &status) == 0 && now - static_cast<double>(status.st_mtime) > unreadableStaleSeconds)
      view.state = LeaseState::kStale;
    return view;
  }
  const std::optional<bool> ended = processHasEnded(view.record->holder);
  if (ended && *ended) {
    view.state = LeaseState::kStale;
    view.why = fmt::format("{} has ended", view.record->holder.name());
  } else if (now > view.record->expires) {
    view.state = LeaseState::kStale;
    view.why = fmt::format("expired {:.0f} s ago, not renewed by {}", now - view.record->expires,
                           view.record->holder.name());
  } else {
    view.state = LeaseState::kLive;
    view.why.clear();
  }
  return view;
}

std::unique_ptr<FileLease> FileLease::tryAcquire(const std::filesystem::path& path, LeaseOptions options,
                                                 LeaseView* busy) {
  if (!(options.ttlSeconds > 0))
    fail("lease {}: the lifetime must be positive, got {}", path.string(), options.ttlSeconds);
  LeaseRecord record;
  record.holder = ProcessIdentity::self();
  record.token = newToken();
  record.ttlSeconds = options.ttlSeconds;
  record.about = options.about;
  std::optional<LeaseView> replaced;
  LeaseView seen;
  // Each round either takes the lease, finds it live, or moves a stale one
  // out of the way; a few rounds settle any race between takers.
  for (int round = 0; round < 8; ++round) {
    const double now = wallClockSeconds();
    record.since = record.renewed = now;
    record.expires = now + options.ttlSeconds;
    const std::size_t bytes = recordSize(record);
    int fd = -1;
    if (createExclusive(path, encode(record, bytes), record.token, fd) == Created::kYes) {
      std::unique_ptr<FileLease> lease(new FileLease(path, std::move(options), record, fd, bytes));
      lease->replaced_ = std::move(replaced);
      removeLeftovers(path, record.ttlSeconds);
      return lease;
    }
    seen = inspectLease(path, options.ttlSeconds);
    if (seen.state == LeaseState::kFree) continue;
    if (seen.state != LeaseState::kStale) break;
    if (takeOver(path, seen, record.token)) {
      replaced = seen;
      record.tookOverFrom = seen.record ? seen.record->holder.name() : "an unreadable lease file";
    }
  }
  if (busy) *busy = seen;
  return nullptr;
}

FileLease::FileLease(std::filesystem::path path, LeaseOptions options, LeaseRecord record, int fd,
                     std::size_t recordBytes)
    : path_(std::move(path)), options_(std::move(options)), record_(std::move(record)), fd_(fd),
      recordBytes_(recordBytes), renewedSteady_(steadySeconds()) {
  renewer_ = std::thread([this] { renewalLoop(); });
}

FileLease::~FileLease() { release(); }

std::string FileLease::renewLocked() {
  std::string bytes;
  const int error = readWhole(path_, bytes);
  if (error == ENOENT) return fmt::format("{} was deleted", path_.string());
  if (error == 0) {
    try {
      const LeaseRecord current = parseRecord(bytes, path_);
      if (current.token != record_.token)
        return fmt::format("{} was taken over by {}", path_.string(), current.holder.name());
    } catch (const Error&) {
      return fmt::format("{} was replaced by a file that is not this lease", path_.string());
    }
  }
  // Other read errors (a file server that does not answer) are not a verdict;
  // the renewal below either succeeds or lets the lease age.
  const double now = wallClockSeconds(), steady = steadySeconds();
  const double late = std::max(now - record_.renewed, steady - renewedSteady_);
  if (late > record_.ttlSeconds / 2)
    return fmt::format("{} was last renewed {:.0f} s ago (this process or its file server stalled)", path_.string(),
                       late);
  LeaseRecord next = record_;
  next.renewed = now;
  next.expires = now + record_.ttlSeconds;
  if (writeAll(fd_, encode(next, recordBytes_))) {
    record_ = next;
    renewedSteady_ = steady;
  }
  return "";
}

void FileLease::renewalLoop() {
  std::unique_lock lock(mutex_);
  const auto interval = std::chrono::duration<double>(record_.ttlSeconds / 6);
  while (!stopping_ && !lost_) {
    wake_.wait_for(lock, interval, [this] { return stopping_; });
    if (stopping_ || lost_) return;
    std::string why;
    try {
      why = renewLocked();
    } catch (const std::exception& e) {  // an exception must not end the process from this thread
      why = e.what();
    }
    if (why.empty()) continue;
    lost_ = true;
    const auto onLost = options_.onLost;
    lock.unlock();
    if (onLost) onLost(why);
    return;
  }
}

bool FileLease::confirm() {
  std::lock_guard lock(mutex_);
  if (lost_ || released_) return false;
  try {
    if (!renewLocked().empty()) lost_ = true;
  } catch (const std::exception&) {
    lost_ = true;
  }
  return !lost_;
}

void FileLease::release() {
  {
    std::lock_guard lock(mutex_);
    if (released_) return;
    released_ = true;
    stopping_ = true;
  }
  wake_.notify_all();
  if (renewer_.joinable()) {
    if (renewer_.get_id() == std::this_thread::get_id())
      renewer_.detach();
    else
      renewer_.join();
  }
  std::string bytes;
  if (!lost_ && readWhole(path_, bytes) == 0) {
    try {
      if (parseRecord(bytes, path_).token == record_.token) ::unlink(path_.c_str());
    } catch (const Error&) {
    }
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace btf
