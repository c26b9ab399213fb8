// btftile bench dress (issue #6, the dressing stage of the benchmark
// harness, paper §4.1): one row per mesh × tile scale with the final map's
// distortion and per-stage times, the same values in CSV and JSON, charts
// written, and unknown meshes named in the error. Procedural meshes only, so
// the test needs no shared data and stays fast.
#include "cli_test_util.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace btf::test {
namespace {

TEST(BenchDress, RowPerMeshAndScaleWithQualityAndStageTimes) {
  ScratchDir dir("bench-dress");
  const CliResult run = runCli(
      {"-q", "bench", "dress", "--meshes", "procedural:sphere,procedural:torus", "--cells", "60,200", "--out", "out"},
      dir.path());
  ASSERT_EQ(run.exitCode, 0) << run.output;
  const nlohmann::json rows = nlohmann::json::parse(readBytes(dir / "out/dress.json"), nullptr, false);
  ASSERT_TRUE(rows.is_array()) << readBytes(dir / "out/dress.json");
  ASSERT_EQ(rows.size(), 4u);
  const char* meshes[] = {"procedural:sphere", "procedural:sphere", "procedural:torus", "procedural:torus"};
  const long long targets[] = {60, 200, 60, 200};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& r = rows[i];
    EXPECT_EQ(r["mesh"], meshes[i]);
    EXPECT_EQ(r["target_cells"].get<long long>(), targets[i]);
    // The map snaps charts to the lattice: the cell count is near the target
    // (within a factor 2 at these small counts) and grows with it.
    const double cells = r["cells"].get<double>();
    EXPECT_GT(cells, 0.5 * static_cast<double>(targets[i])) << r.dump();
    EXPECT_LT(cells, 2.0 * static_cast<double>(targets[i])) << r.dump();
    EXPECT_GT(r["charts"].get<long long>(), 0);
    EXPECT_GE(r["flipped"].get<long long>(), 0);
    // Normalised area ratios: p5 ≤ median ≤ p95, spread = p95 / p5 ≥ 1.
    const double p5 = r["area_p5"], median = r["area_median"], p95 = r["area_p95"];
    EXPECT_GT(p5, 0);
    EXPECT_LE(p5, median);
    EXPECT_LE(median, p95);
    EXPECT_NEAR(r["area_spread"].get<double>(), p95 / p5, 1e-9 * p95 / p5);
    EXPECT_LE(r["angle_median_deg"].get<double>(), r["angle_p95_deg"].get<double>());
    EXPECT_LE(r["angle_p95_deg"].get<double>(), r["angle_max_deg"].get<double>());
    // The total is the sum of the stages (each non-negative).
    double sum = 0;
    for (const char* stage : {"validate_s", "label_s", "map_s", "cells_s", "tiling_s", "frames_s"}) {
      EXPECT_GE(r[stage].get<double>(), 0) << stage;
      sum += r[stage].get<double>();
    }
    EXPECT_NEAR(r["total_s"].get<double>(), sum, 1e-9 + 1e-9 * sum);
  }
  EXPECT_GT(rows[1]["cells"].get<double>(), rows[0]["cells"].get<double>());
  EXPECT_GT(rows[3]["cells"].get<double>(), rows[2]["cells"].get<double>());
  // CSV: a header and one line per row.
  const std::string csv = readBytes(dir / "out/dress.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_EQ(csv.rfind("mesh,triangles,target_cells,cells,", 0), 0u) << csv;
  // Both charts, as PNG files.
  for (const char* png : {"out/dress_angle.png", "out/dress_area.png"})
    EXPECT_EQ(readBytes(dir / png).substr(1, 3), "PNG") << png;
}

TEST(BenchDress, UnknownMeshesAreNamed) {
  ScratchDir dir("bench-dress-bad");
  const CliResult shape = runCli({"-q", "bench", "dress", "--meshes", "procedural:teapot", "--out", "out"}, dir.path());
  EXPECT_NE(shape.exitCode, 0);
  EXPECT_NE(shape.output.find("procedural:teapot"), std::string::npos) << shape.output;
  const CliResult file = runCli({"-q", "bench", "dress", "--meshes", "nosuchmesh", "--mesh-dir", ".", "--out", "out"},
                                dir.path());
  EXPECT_NE(file.exitCode, 0);
  EXPECT_NE(file.output.find("nosuchmesh"), std::string::npos) << file.output;
}

}  // namespace
}  // namespace btf::test
