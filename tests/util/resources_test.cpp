#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace btf {
namespace {

TEST(ParseByteSize, UnitsAndErrors) {
  EXPECT_EQ(parseByteSize("2G", "--mem"), 2ull << 30);
  EXPECT_EQ(parseByteSize("512M", "--mem"), 512ull << 20);
  EXPECT_EQ(parseByteSize("1.5GiB", "--mem"), 3ull << 29);
  EXPECT_EQ(parseByteSize("1000", "--mem"), 1000u);
  EXPECT_THROW(parseByteSize("lots", "--mem"), Error);
  EXPECT_THROW(parseByteSize("-1G", "--mem"), Error);
  EXPECT_THROW(parseByteSize("3X", "--mem"), Error);
}

TEST(AtomicFile, FailureKeepsTheOldFile) {
  const auto dir = std::filesystem::temp_directory_path() / "btftile_atomic_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.txt";
  writeFileAtomically(path, "old");
  {
    AtomicFile file(path);
    file.writeString("half of the new");
    // destroyed without commit(): as if an exception interrupted the writer
  }
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename(), "out.txt") << "temporary file left behind";
  writeFileAtomically(path, "new");
  std::ifstream again(path);
  again >> text;
  EXPECT_EQ(text, "new");
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, MissingFolderIsAClearError) {
  try {
    AtomicFile file("/nonexistent-folder-xyz/out.bin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder-xyz"), std::string::npos);
  }
}

}  // namespace
}  // namespace btf
