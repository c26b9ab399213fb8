#pragma once
// Outputs are written atomically: into "<path>.tmp-<pid>" beside the target,
// flushed, then renamed over it. A failure (exception, crash, Ctrl-C) never
// leaves a half-written file under the final name, and an existing file is
// only replaced once the new one is complete.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

namespace btf {

class AtomicFile {
public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t bytes);
  template <typename T>
  void write(std::span<const T> values) {
    write(values.data(), values.size_bytes());
  }
  void writeString(const std::string& text) { write(text.data(), text.size()); }
  // Flushes, fsyncs and renames onto the target. Throws btf::Error on failure.
  void commit();
  // Where data goes before commit (for writers that need a path, e.g. OpenImageIO).
  const std::filesystem::path& tempPath() const { return temp_; }

private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Whole-file helper.
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);

// Renames `temp` onto `target` after a writer finished with it (the OIIO path).
void commitTempFile(const std::filesystem::path& temp, const std::filesystem::path& target);

// "<target>.tmp-<pid><ext>": keeps the extension so format-sniffing writers work.
std::filesystem::path tempPathFor(const std::filesystem::path& target);

}  // namespace btf
