// Leases on a shared folder: exclusive while live, renewed, taken over once
// stale (expired, or its holder ended) by exactly one of many takers, and a
// holder that stalled past its expiry finds out and stops.
#include "engine/util/file_lease.h"
#include "foreign_lease.h"

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace btf {
namespace {

using test::writeForeignLease;

class LeaseFolder {
public:
  explicit LeaseFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("btftile-lease-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~LeaseFolder() { std::filesystem::remove_all(path_); }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::vector<std::string> names() const {
    std::vector<std::string> result;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) result.push_back(entry.path().filename());
    return result;
  }

private:
  std::filesystem::path path_;
};

LeaseOptions options(double ttl) {
  LeaseOptions o;
  o.ttlSeconds = ttl;
  o.about = {{"job", "a"}, {"step", "gen"}};
  return o;
}

TEST(FileLease, ExclusiveWhileLiveThenFree) {
  LeaseFolder dir("exclusive");
  const auto path = dir / "a@gen.lease";
  auto first = FileLease::tryAcquire(path, options(30));
  ASSERT_TRUE(first);
  EXPECT_EQ(first->record().holder, ProcessIdentity::self());
  EXPECT_FALSE(first->replaced());

  LeaseView busy;
  EXPECT_FALSE(FileLease::tryAcquire(path, options(30), &busy));
  EXPECT_EQ(busy.state, LeaseState::kLive);
  ASSERT_TRUE(busy.record);
  EXPECT_EQ(busy.record->token, first->record().token);
  EXPECT_EQ(busy.record->about["step"], "gen");
  EXPECT_TRUE(first->confirm());

  first->release();
  EXPECT_EQ(inspectLease(path, 30).state, LeaseState::kFree);
  EXPECT_TRUE(dir.names().empty()) << "no temporary files left";
  EXPECT_TRUE(FileLease::tryAcquire(path, options(30)));
}

TEST(FileLease, RenewedWhileHeld) {
  LeaseFolder dir("renew");
  const auto path = dir / "a@gen.lease";
  const double ttl = 0.6;  // renewed every 0.1 s
  auto lease = FileLease::tryAcquire(path, options(ttl));
  ASSERT_TRUE(lease);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // 2.5 lifetimes
  const LeaseView view = inspectLease(path, ttl);
  EXPECT_EQ(view.state, LeaseState::kLive) << view.why;
  ASSERT_TRUE(view.record);
  EXPECT_GT(view.record->renewed, view.record->since + 1.0);
  EXPECT_EQ(view.bytes.size() % 512, 0u) << "renewals rewrite a fixed-size record";
}

TEST(FileLease, ExpiredLeaseIsTakenOverByExactlyOneOfManyTakers) {
  LeaseFolder dir("race");
  const auto path = dir / "a@gen.lease";
  for (int round = 0; round < 10; ++round) {
    writeForeignLease(path, 100, 30);
    ASSERT_EQ(inspectLease(path, 30).state, LeaseState::kStale);
    std::atomic<int> winners{0};
    std::vector<std::unique_ptr<FileLease>> won(8);
    std::vector<std::thread> takers;
    for (int t = 0; t < 8; ++t)
      takers.emplace_back([&, t] {
        won[static_cast<std::size_t>(t)] = FileLease::tryAcquire(path, options(30));
        if (won[static_cast<std::size_t>(t)]) ++winners;
      });
    for (auto& t : takers) t.join();
    ASSERT_EQ(winners.load(), 1) << "round " << round;
    for (const auto& lease : won)
      if (lease) {
        // The winner moved the stale lease away itself, or took the name
        // another taker had just cleared and then lost to it.
        if (lease->replaced()) {
          EXPECT_EQ(lease->record().tookOverFrom, "elsewhere:4242");
          EXPECT_NE(lease->replaced()->why.find("expired"), std::string::npos) << lease->replaced()->why;
        }
        EXPECT_TRUE(lease->confirm());
      }
    won.clear();
    EXPECT_TRUE(dir.names().empty()) << "round " << round;
  }
}

TEST(FileLease, LiveForeignLeaseIsLeftAlone) {
  LeaseFolder dir("foreign");
  const auto path = dir / "a@gen.lease";
  writeForeignLease(path, 1, 30);  // renewed a second ago on another host: its pid means nothing here
  LeaseView busy;
  EXPECT_FALSE(FileLease::tryAcquire(path, options(30), &busy));
  EXPECT_EQ(busy.state, LeaseState::kLive);
  EXPECT_EQ(busy.record->holder.name(), "elsewhere:4242");
}

TEST(FileLease, LeaseOfAKilledProcessOnThisHostIsStaleAtOnce) {
  LeaseFolder dir("killed");
  const auto path = dir / "a@gen.lease";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto lease = FileLease::tryAcquire(path, options(3600));
    ::raise(SIGKILL);  // dies holding an hour-long lease
    ::_exit(1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const LeaseView view = inspectLease(path, 3600);
  ASSERT_EQ(view.state, LeaseState::kStale);
  EXPECT_NE(view.why.find("has ended"), std::string::npos) << view.why;
  auto lease = FileLease::tryAcquire(path, options(30));
  ASSERT_TRUE(lease);
  EXPECT_EQ(lease->record().tookOverFrom, view.record->holder.name());
}

TEST(FileLease, HolderThatStalledPastExpiryFindsOutAndStops) {
  LeaseFolder dir("stall");
  const auto path = dir / "a@gen.lease";
  const double ttl = 0.6;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    LeaseOptions o = options(ttl);
    o.onLost = [](const std::string&) { ::_exit(42); };
    auto lease = FileLease::tryAcquire(path, o);
    const char byte = lease ? 1 : 0;
    [[maybe_unused]] const ssize_t n = ::write(ready[1], &byte, 1);
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // "works" until told it lost the lease
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ASSERT_EQ(byte, 1);
  // Freeze the holder (as SIGSTOP, a suspended job or a hung file server
  // would) past its expiry; on this host it still exists, so only the
  // expiry makes its lease stale.
  ::kill(child, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(900));
  auto taker = FileLease::tryAcquire(path, options(30));
  ASSERT_TRUE(taker) << leaseStateName(inspectLease(path, ttl).state);
  ::kill(child, SIGCONT);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 42) << "the stalled holder must learn it lost the lease";
  EXPECT_TRUE(taker->confirm()) << "and must leave the new holder's lease alone";
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(FileLease, UnreadableFileIsBusyUntilOld) {
  LeaseFolder dir("unreadable");
  const auto path = dir / "a@gen.lease";
  std::ofstream(path) << "";  // what an exclusive create without content looks like
  EXPECT_EQ(inspectLease(path, 30).state, LeaseState::kUnreadable);
  EXPECT_FALSE(FileLease::tryAcquire(path, options(30)));
  EXPECT_EQ(inspectLease(path, 0.0).state, LeaseState::kStale) << "an unreadable file older than the lifetime";
}

}  // namespace
}  // namespace btf
