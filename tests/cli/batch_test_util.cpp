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

std::string quickJobs(const std::vector<std::string>& moreJobs) {
  std::string jobs = R"({
  "library": "lib",
  "defaults": {"size": 16, "dirs": "dirs9.txt", "light_bands": 2, "view_bands": 2, "set": "planar16",
               "tile_size": 8, "edge_height": 2, "rank": 4},
  "jobs": [
    {"name": "a", "preset": "wrinkles"},
    {"name": "b", "preset": "holes", "seed": 2, "method": "diamond"},
    {"name": "c", "preset": "floortile"})";
  for (const std::string& job : moreJobs) jobs += ",\n    " + job;
  return jobs + "\n  ]\n}\n";
}

void writeNineDirections(const std::filesystem::path& path) {
  std::ofstream(path) << "0 0\n30 0\n30 90\n30 180\n30 270\n60 45\n60 135\n60 225\n60 315\n";
}

}  // namespace btf::test
