#pragma once
// A feature of the exemplar (paper §3.3, Fig. 7): a set of texels of the
// UNTURNED exemplar, stored as a bounding box and a mask inside it. Made by
// segmentation (engine/edit/segmentation.h), placed onto edge strips and tile
// interiors by synthesis constraints (synthesis_constraints.h), where its
// texels are pinned: copied verbatim and never cut through.
#include <cstdint>
#include <string>
#include <vector>

namespace btf::engine {

struct FeatureMask {
  std::string name;
  int x = 0, y = 0;               // box origin in the exemplar, texels
  int width = 0, height = 0;      // box size, texels
  std::vector<std::uint8_t> mask; // width × height, row-major; 1 = feature texel, 0 = not
  bool contains(int bx, int by) const {
    return bx >= 0 && by >= 0 && bx < width && by < height &&
           mask[static_cast<std::size_t>(by) * width + bx] != 0;
  }
  bool operator==(const FeatureMask&) const = default;
};

}  // namespace btf::engine
