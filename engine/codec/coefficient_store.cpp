#include "engine/codec/coefficient_store.h"

#include "engine/util/error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace btf::engine {

CoefficientStore::CoefficientStore(std::uint64_t floatsPerRow, int height, std::uint64_t memoryLimit,
                                   const std::filesystem::path& spillFolder)
    : floatsPerRow_(floatsPerRow), height_(height) {
  if (bytes() <= memoryLimit) {
    memory_.resize(floatsPerRow_ * static_cast<std::uint64_t>(height_));
    return;
  }
  spillPath_ = spillFolder / fmt::format(".btftile-coefficients-{}.tmp", ::getpid());
  fd_ = ::open(spillPath_.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  if (fd_ < 0) fail("cannot create temporary file {}: {}", spillPath_.string(), std::strerror(errno));
  ::unlink(spillPath_.c_str());  // gone when closed, even after a crash
}

CoefficientStore::~CoefficientStore() {
  if (fd_ >= 0) ::close(fd_);
}

void CoefficientStore::writeRows(int y0, int rows, std::span<const float> values) {
  const std::uint64_t count = floatsPerRow_ * static_cast<std::uint64_t>(rows);
  BTF_CHECK(values.size() == count && y0 >= 0 && y0 + rows <= height_);
  const std::uint64_t first = floatsPerRow_ * static_cast<std::uint64_t>(y0);
  if (inMemory()) {
    std::memcpy(memory_.data() + first, values.data(), count * sizeof(float));
    return;
  }
  const auto* bytes = reinterpret_cast<const char*>(values.data());
  std::uint64_t done = 0, total = count * sizeof(float);
  while (done < total) {
    const ssize_t n = ::pwrite(fd_, bytes + done, total - done, static_cast<off_t>(first * sizeof(float) + done));
    if (n <= 0) fail("cannot write temporary coefficients to {}: {}", spillPath_.string(), std::strerror(errno));
    done += static_cast<std::uint64_t>(n);
  }
}

void CoefficientStore::readRows(int y0, int rows, std::span<float> values) const {
  const std::uint64_t count = floatsPerRow_ * static_cast<std::uint64_t>(rows);
  BTF_CHECK(values.size() == count && y0 >= 0 && y0 + rows <= height_);
  const std::uint64_t first = floatsPerRow_ * static_cast<std::uint64_t>(y0);
  if (inMemory()) {
    std::memcpy(values.data(), memory_.data() + first, count * sizeof(float));
    return;
  }
  auto* bytes = reinterpret_cast<char*>(values.data());
  std::uint64_t done = 0, total = count * sizeof(float);
  while (done < total) {
    const ssize_t n = ::pread(fd_, bytes + done, total - done, static_cast<off_t>(first * sizeof(float) + done));
    if (n <= 0) fail("cannot read temporary coefficients from {}: {}", spillPath_.string(), std::strerror(errno));
    done += static_cast<std::uint64_t>(n);
  }
}

}  // namespace btf::engine
