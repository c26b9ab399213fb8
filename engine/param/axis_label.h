#pragma once
// The six polycube face directions a triangle can be labelled with, and the
// small vocabulary every labeling stage shares (axis, sign, opposite, name).
//
// Label values are ordered so that label / 2 is the axis (0 = X, 1 = Y,
// 2 = Z) and label % 2 the sign (0 = +, 1 = −); two labels are opposite when
// they differ only in the sign bit.
#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace btf::engine {

enum class AxisLabel : std::uint8_t { PosX, NegX, PosY, NegY, PosZ, NegZ };

inline constexpr int kLabelCount = 6;
inline constexpr std::array<AxisLabel, kLabelCount> kAllLabels{AxisLabel::PosX, AxisLabel::NegX, AxisLabel::PosY,
                                                               AxisLabel::NegY, AxisLabel::PosZ, AxisLabel::NegZ};

constexpr int labelIndex(AxisLabel label) { return static_cast<int>(label); }
constexpr AxisLabel labelFromIndex(int index) { return static_cast<AxisLabel>(index); }
// 0 = X, 1 = Y, 2 = Z.
constexpr int labelAxis(AxisLabel label) { return labelIndex(label) / 2; }
// +1 or −1.
constexpr int labelSign(AxisLabel label) { return labelIndex(label) % 2 == 0 ? 1 : -1; }
constexpr AxisLabel oppositeLabel(AxisLabel label) { return labelFromIndex(labelIndex(label) ^ 1); }
constexpr bool areOpposite(AxisLabel a, AxisLabel b) { return (labelIndex(a) ^ 1) == labelIndex(b); }
constexpr AxisLabel makeLabel(int axis, int sign) { return labelFromIndex(2 * axis + (sign > 0 ? 0 : 1)); }

// Unit direction of the label (the outward normal of that polycube face).
inline Eigen::Vector3d labelDirection(AxisLabel label) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  d[labelAxis(label)] = static_cast<double>(labelSign(label));
  return d;
}

constexpr const char* labelName(AxisLabel label) {
  constexpr std::array<const char*, kLabelCount> kNames{"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return kNames[static_cast<std::size_t>(labelIndex(label))];
}

}  // namespace btf::engine
