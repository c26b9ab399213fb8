#include "batch_test_util.h"


#include <fstream>

namespace btf::test {

LibraryBytes libraryOutputs(const std::filesystem::path& library) {
  LibraryBytes bytes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(library, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (name.front() != '.' && (ext == ".btfraw" || ext == ".shbtf" || ext == ".btftiles"))
      bytes[name] = readBytes(entry.path());
  }
  return bytes;
}

std::string leftovers(const std::filesystem::path& library) {
  std::string names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(library, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() || (!name.starts_with(".") && entry.path().extension() != ".lease")) continue;
    if (!names.empty()) names += ' ';
    names += std::filesystem::relative(entry.path(), library).string();
  }
  return names;
}

void writeNineDirections(const std::filesystem::path& path) {
  std::ofstream(path) << "0 0\n30 0\n30 90\n30 180\n30 270\n60 45\n60 135\n60 225\n60 315\n";
}

}  // namespace btf::test
