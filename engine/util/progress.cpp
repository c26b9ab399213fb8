#include "engine/util/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace btf {

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)), total_(std::max<std::uint64_t>(total, 1)), quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0) {}

Progress::~Progress() {
  if (!finished_ && !quiet_ && tty_ && lastDraw_ >= 0) std::fputs("\n", stderr);
}

void Progress::advance(std::uint64_t amount) {
  const std::uint64_t done = done_.fetch_add(amount) + amount;
  if (quiet_) return;
  std::unique_lock lock(drawMutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  draw(std::min(done, total_), false);
}

void Progress::draw(std::uint64_t done, bool final) {
  const double now = clock_.seconds();
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const int decile = static_cast<int>(fraction * 10);
  if (!final) {
    if (tty_ && lastDraw_ >= 0 && now - lastDraw_ < 0.2) return;
    if (!tty_ && decile == lastDecile_) return;
  }
  lastDraw_ = now;
  lastDecile_ = decile;
  const int width = 30;
  const int filled = static_cast<int>(fraction * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  std::string eta = "ETA --";
  if (fraction > 0.01 && !final) eta = "ETA " + formatSeconds(now / fraction - now);
  if (final) eta = formatSeconds(now);
  fmt::print(stderr, "{}{:<12} [{}] {:3.0f}%  {}{}", tty_ ? "\r" : "", label_, bar, fraction * 100,
             eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  {
    std::lock_guard lock(drawMutex_);
    draw(total_, true);
  }
  fmt::print(stderr, "{}{} done in {}, peak memory {}\n", tty_ ? "\n" : "", label_,
             formatSeconds(clock_.seconds()), formatBytes(peakResidentBytes()));
}

}  // namespace btf
