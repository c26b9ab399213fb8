// Direction sets of measured BTFs (UBO2003, UBO2014 dome, or a list from a file)
// and their solid angles. Layouts from notes/btf_formats.md.
#include "engine/btf/directions.h"

#include "engine/sh/basis.h"
#include "engine/util/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace btf::engine {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// One ring of `count` azimuths at polar angle `thetaDeg`, starting at `offsetDeg`.
void appendRing(std::vector<Direction>& out, double thetaDeg, int count, double offsetDeg,
                bool wrapToSigned) {
  for (int j = 0; j < count; ++j) {
    double phi = offsetDeg + 360.0 * j / count;
    if (wrapToSigned && phi >= 180.0) phi -= 360.0;
    out.push_back({thetaDeg, phi});
  }
}

// Number of hemisphere points used to estimate the Voronoi areas: each point
// stands for 2π/N sr, so the areas sum to 2π exactly and the error per
// direction is about one point per unit of boundary length (< 0.5% at 81 dirs).
constexpr int kSolidAnglePoints = 100'000;

}  // namespace

Eigen::Vector3d Direction::vector() const {
  return directionFromAngles(thetaDeg * kDegToRad, phiDeg * kDegToRad);
}

DirectionSet::DirectionSet(std::string name, std::vector<Direction> directions)
    : name_(std::move(name)), directions_(std::move(directions)) {}

DirectionSet DirectionSet::ubo2003() {
  // φ = j·360/n with j = 0..n-1, in [0, 360) as in the UBO2003 file names.
  std::vector<Direction> d;
  const double thetas[] = {0, 15, 30, 45, 60, 75};
  const int counts[] = {1, 6, 12, 18, 20, 24};
  for (int r = 0; r < 6; ++r) appendRing(d, thetas[r], counts[r], 0.0, false);
  return DirectionSet("ubo2003", std::move(d));
}

DirectionSet DirectionSet::ubo2014() {
  // btflib create_ubo_dome1_sampling: azimuths ≥ 180° wrapped to [−180, 180).
  std::vector<Direction> d;
  const double thetas[] = {0, 11, 23.5, 30, 37.5, 45, 52.5, 60, 67.5, 75};
  const int counts[] = {1, 6, 12, 12, 12, 18, 18, 24, 24, 24};
  const double offsets[] = {0, 15, 0, 15, 0, 0, 7.5, 0, 7.5, 0};
  for (int r = 0; r < 10; ++r) appendRing(d, thetas[r], counts[r], offsets[r], true);
  return DirectionSet("ubo2014", std::move(d));
}

DirectionSet DirectionSet::byName(const std::string& nameOrPath) {
  if (nameOrPath == "ubo2003") return ubo2003();
  if (nameOrPath == "ubo2014") return ubo2014();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(nameOrPath, ec))
    fail("unknown direction set '{}': expected ubo2003, ubo2014 or a text file of \"theta phi\" lines",
         nameOrPath);
  return fromFile(nameOrPath);
}

DirectionSet DirectionSet::fromFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail("cannot read direction file {}", path.string());
  std::vector<Direction> d;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    double theta = 0, phi = 0;
    if (!(fields >> theta)) {
      if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;  // blank line
      fail("direction file {} line {}: expected \"theta phi\" in degrees, got '{}'", path.string(),
           lineNo, line);
    }
    fields >> std::ws;
    if (fields.peek() == ',') fields.get();
    std::string rest;
    if (!(fields >> phi) || (fields >> rest))
      fail("direction file {} line {}: expected \"theta phi\" in degrees, got '{}'", path.string(),
           lineNo, line);
    if (!std::isfinite(theta) || !std::isfinite(phi) || theta < 0 || theta > 90)
      fail("direction file {} line {}: theta {} is outside [0, 90] degrees", path.string(), lineNo,
           theta);
    const Direction dir{theta, phi};
    for (std::size_t i = 0; i < d.size(); ++i)
      if (d[i].vector().dot(dir.vector()) > std::cos(1e-4 * kDegToRad))
        fail("direction file {} line {}: direction ({}°, {}°) repeats direction {} of the file", path.string(),
             lineNo, theta, phi, i + 1);
    d.push_back(dir);
  }
  if (d.empty()) fail("direction file {} lists no directions", path.string());
  return DirectionSet(path.filename().string(), std::move(d));
}

std::vector<Eigen::Vector3d> DirectionSet::vectors() const {
  std::vector<Eigen::Vector3d> v;
  v.reserve(directions_.size());
  for (const auto& d : directions_) v.push_back(d.vector());
  return v;
}

std::vector<double> DirectionSet::solidAngles() const {
  // Assign a Fibonacci point set (uniform in z = cosθ, so equal area per point)
  // to the nearest direction. Deterministic, no randomness.
  std::vector<double> areas(directions_.size(), 0.0);
  if (directions_.empty()) return areas;
  const auto dirs = vectors();
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double pointArea = 2.0 * std::numbers::pi / kSolidAnglePoints;
  std::vector<int> counts(dirs.size(), 0);
  for (int i = 0; i < kSolidAnglePoints; ++i) {
    const double z = (i + 0.5) / kSolidAnglePoints;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    const Eigen::Vector3d p(r * std::cos(phi), r * std::sin(phi), z);
    std::size_t best = 0;
    double bestDot = -2;
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      const double dot = p.dot(dirs[k]);
      if (dot > bestDot) {
        bestDot = dot;
        best = k;
      }
    }
    ++counts[best];
  }
  for (std::size_t k = 0; k < dirs.size(); ++k) areas[k] = counts[k] * pointArea;
  return areas;
}

int DirectionSet::find(const Direction& d, double toleranceDeg) const {
  // Angular distance between unit vectors, so φ wrap-around (−172.5 vs 187.5)
  // and the pole (any φ at θ = 0) compare equal.
  const Eigen::Vector3d q = d.vector();
  int best = -1;
  double bestAngle = toleranceDeg * kDegToRad;
  for (std::size_t i = 0; i < directions_.size(); ++i) {
    const Eigen::Vector3d p = directions_[i].vector();
    const double angle = std::atan2(p.cross(q).norm(), p.dot(q));
    if (angle <= bestAngle) {
      bestAngle = angle;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace btf::engine
