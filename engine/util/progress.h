#pragma once
// Progress of a long step on stderr: "compress  [#####.....]  48%  ETA 3.1 s".
// Redraws in place on a terminal, prints every 10% otherwise (logs stay short).
// A quiet Progress prints nothing. Thread-safe: advance() may be called from
// worker threads.
#include "engine/util/resources.h"

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace btf {

class Progress {
public:
  Progress(std::string label, std::uint64_t total, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::uint64_t amount = 1);
  // Prints the final line: "<label> done in 2.4 s, peak memory 310 MiB".
  void finish();
  double seconds() const { return clock_.seconds(); }

private:
  void draw(std::uint64_t done, bool final);

  std::string label_;
  std::uint64_t total_;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  std::atomic<std::uint64_t> done_{0};
  std::mutex drawMutex_;
  double lastDraw_ = -1;
  int lastDecile_ = -1;
  Stopwatch clock_;
};

}  // namespace btf
