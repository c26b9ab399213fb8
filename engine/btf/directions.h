#pragma once
// Direction sets of measured BTFs, in the local tile frame of DESIGN.md:
// z = surface normal, θ from +z, φ from +x, both stored in degrees as they
// appear in file names and headers.
#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace btf::engine {

struct Direction {
  double thetaDeg = 0;
  double phiDeg = 0;
  Eigen::Vector3d vector() const;  // unit vector
  bool operator==(const Direction&) const = default;
};

class DirectionSet {
public:
  DirectionSet() = default;
  DirectionSet(std::string name, std::vector<Direction> directions);

  // UBO2003: θ 0/15/30/45/60/75° with 1/6/12/18/20/24 azimuths (81).
  static DirectionSet ubo2003();
  // UBO2014 dome (151), btflib create_ubo_dome1_sampling (notes/btf_formats.md).
  static DirectionSet ubo2014();
  // "ubo2003" | "ubo2014" | a path to a text file with one "θ φ" (degrees) per line
  // ('#' comments allowed). Throws btf::Error naming the file and line.
  static DirectionSet byName(const std::string& nameOrPath);
  static DirectionSet fromFile(const std::filesystem::path& path);

  const std::string& name() const { return name_; }
  std::size_t size() const { return directions_.size(); }
  const Direction& operator[](std::size_t i) const { return directions_[i]; }
  const std::vector<Direction>& directions() const { return directions_; }
  std::vector<Eigen::Vector3d> vectors() const;
  // Solid angle (steradians) each direction stands for on the upper
  // hemisphere: nearest-direction (spherical Voronoi) areas, estimated with a
  // fixed deterministic point set; they sum to 2π.
  std::vector<double> solidAngles() const;
  // Index of the direction equal to d within `toleranceDeg`, or -1.
  int find(const Direction& d, double toleranceDeg = 0.01) const;

private:
  std::string name_;
  std::vector<Direction> directions_;
};

}  // namespace btf::engine
