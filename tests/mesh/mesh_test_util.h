#pragma once
// Helpers for the mesh tests: a per-test temporary folder and file writing.
#include "engine/mesh/topology.h"
#include "engine/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace btf::engine::testing {

// A fresh folder per test, named after it, under the system temp folder.
inline std::filesystem::path testDir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "btftile_mesh_test" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  out << contents;
  return path;
}

inline std::filesystem::path sharedMesh(const char* name) {
  return std::filesystem::path(BTFTILE_SHARED_DIR) / "data" / "meshes" / name;
}

// Genus of the single component of a connected mesh.
inline int genusOf(const TriangleMesh& mesh) {
  const MeshTopology topology(mesh);
  EXPECT_EQ(topology.componentCount(), 1);
  return topology.components().at(0).genus;
}

}  // namespace btf::engine::testing
