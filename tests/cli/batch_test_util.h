#pragma once
// Shared by the batch tests: a library's outputs as bytes, what a run left
// behind, and lease files as other machines would leave them.
#include "cli_test_util.h"
#include "../util/foreign_lease.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace btf::test {

// Output file name → bytes, for every .btfraw, .shbtf and .btftiles of `library`.
using LibraryBytes = std::map<std::string, std::string>;
LibraryBytes libraryOutputs(const std::filesystem::path& library);

// Staging files, temporaries and lease files left in `library` (names,
// space-separated; "" when clean).
std::string leftovers(const std::filesystem::path& library);

// A job file of three quick jobs on the directions of writeNineDirections
// (16² texels, 2×2 bands, Planar16 tiles of 8², about a second each): a
// (wrinkles, four-step), b (holes, diamond), c (floortile, four-step), then
// `moreJobs` (JSON objects); library "lib".
std::string quickJobs(const std::vector<std::string>& moreJobs = {});

// Nine directions (normal, 30° and 60° rings): small BTFs for quick jobs.
void writeNineDirections(const std::filesystem::path& path);

}  // namespace btf::test
