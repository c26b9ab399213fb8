#pragma once
// Wall-clock timing and process memory, for the summaries every long step prints.
#include <chrono>
#include <cstdint>
#include <string>

namespace btf {

class Stopwatch {
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  // Seconds since construction or the last reset().
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

private:
  std::chrono::steady_clock::time_point start_;
};

// Peak resident set size of this process so far, in bytes (VmHWM).
std::uint64_t peakResidentBytes();
// Current resident set size in bytes (VmRSS).
std::uint64_t currentResidentBytes();
// "1.25 GiB", "340 MiB", ...
std::string formatBytes(std::uint64_t bytes);
// "2.4 s", "3 min 05 s", ...
std::string formatSeconds(double seconds);
// Parses "2G", "512M", "1.5GiB", "1000000" (bytes). Throws btf::Error naming `what`.
std::uint64_t parseByteSize(const std::string& text, const std::string& what);

}  // namespace btf
