#include "engine/util/atomic_file.h"

#include "engine/util/error.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace btf {

std::filesystem::path tempPathFor(const std::filesystem::path& target) {
  std::filesystem::path temp = target;
  temp.replace_filename(fmt::format(".{}.tmp-{}{}", target.stem().string(), ::getpid(),
                                    target.extension().string()));
  return temp;
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(tempPathFor(target_)) {
  if (target_.has_parent_path() && !std::filesystem::exists(target_.parent_path()))
    fail("cannot write {}: folder {} does not exist", target_.string(), target_.parent_path().string());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) fail("cannot write {}: {}", temp_.string(), std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (bytes == 0) return;
  if (std::fwrite(data, 1, bytes, file_) != bytes)
    fail("cannot write {}: {}", target_.string(), std::strerror(errno));
}

void AtomicFile::commit() {
  if (std::fflush(file_) != 0 || ::fsync(fileno(file_)) != 0)
    fail("cannot write {}: {}", target_.string(), std::strerror(errno));
  std::fclose(file_);
  file_ = nullptr;
  commitTempFile(temp_, target_);
  committed_ = true;
}

void commitTempFile(const std::filesystem::path& temp, const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::rename(temp, target, error);
  if (error) {
    std::filesystem::remove(temp, error);
    fail("cannot write {}: rename failed: {}", target.string(), error.message());
  }
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  AtomicFile file(path);
  file.writeString(contents);
  file.commit();
}

}  // namespace btf
