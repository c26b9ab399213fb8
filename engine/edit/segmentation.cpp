// Feature extraction by seeded flood fill, and the mask edits that clean a
// segmentation up (paper §3.3, Fig. 7: features the user marks on the sample).
// Every result is re-boxed tightly (featureFromFullMask), so a feature's box
// is always the smallest one holding its texels.
#include "engine/edit/segmentation.h"

#include "engine/util/error.h"

#include <algorithm>
#include <cmath>

namespace btf::engine {
namespace {

double luminance(const Eigen::Vector3f& c) { return kLuminanceWeights.cast<double>().dot(c.cast<double>()); }

void checkImage(const ExemplarImage& image, const char* what) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    fail("{}: the exemplar image is {}×{} with {} floats, expected 3 per texel", what, image.width, image.height,
         image.rgb.size());
}

void checkExemplarSize(int width, int height, const char* what) {
  if (width < 1 || height < 1) fail("{}: exemplar size {}×{} must be positive", what, width, height);
}

// The 4-connected components of a full mask, labels 1.. in raster order of
// their first texel (0 = background). Returns the number of components.
int labelComponents(const std::vector<std::uint8_t>& full, int width, int height, std::vector<int>& labels) {
  labels.assign(full.size(), 0);
  int count = 0;
  std::vector<int> stack;
  for (int start = 0; start < width * height; ++start) {
    if (!full[static_cast<std::size_t>(start)] || labels[static_cast<std::size_t>(start)]) continue;
    ++count;
    labels[static_cast<std::size_t>(start)] = count;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % width, y = i / width;
      const int next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const auto& n : next) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= width || n[1] >= height) continue;
        const auto j = static_cast<std::size_t>(n[1]) * width + n[0];
        if (full[j] && !labels[j]) labels[j] = count, stack.push_back(static_cast<int>(j));
      }
    }
  }
  return count;
}

void checkMask(const FeatureMask& feature) {
  if (feature.width < 0 || feature.height < 0 ||
      feature.mask.size() != static_cast<std::size_t>(feature.width) * static_cast<std::size_t>(feature.height))
    fail("feature '{}': {}×{} box but {} mask entries", feature.name, feature.width, feature.height,
         feature.mask.size());
}

}  // namespace

double relativeColourDistance(const Eigen::Vector3f& colour, const Eigen::Vector3f& seed, double floor) {
  BTF_DCHECK(floor > 0);
  return (colour - seed).cast<double>().norm() / std::max(luminance(seed), floor);
}

FeatureMask floodFillFeature(const ExemplarImage& image, int seedX, int seedY, double threshold,
                             const std::string& name) {
  checkImage(image, "flood fill");
  if (seedX < 0 || seedY < 0 || seedX >= image.width || seedY >= image.height)
    fail("flood fill: seed ({}, {}) lies outside the {}×{} exemplar", seedX, seedY, image.width, image.height);
  if (!std::isfinite(threshold) || threshold < 0) fail("flood fill: threshold {} must be finite and ≥ 0", threshold);
  double meanLuminance = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) meanLuminance += luminance(image.at(x, y));
  meanLuminance /= static_cast<double>(image.width) * image.height;
  const double floor = meanLuminance > 0 ? 0.01 * meanLuminance : 1e-6;
  const Eigen::Vector3f seed = image.at(seedX, seedY);

  const int w = image.width, h = image.height;
  std::vector<std::uint8_t> full(static_cast<std::size_t>(w) * h, 0);
  std::vector<int> stack{seedY * w + seedX};
  full[static_cast<std::size_t>(seedY) * w + seedX] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int x = i % w, y = i / w;
    const int next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= w || n[1] >= h) continue;
      const auto j = static_cast<std::size_t>(n[1]) * w + n[0];
      if (full[j] || relativeColourDistance(image.at(n[0], n[1]), seed, floor) > threshold) continue;
      full[j] = 1;
      stack.push_back(static_cast<int>(j));
    }
  }
  return featureFromFullMask(full, w, h, name);
}

std::int64_t featureArea(const FeatureMask& feature) {
  return std::count_if(feature.mask.begin(), feature.mask.end(), [](std::uint8_t v) { return v != 0; });
}

FeatureMask featureFromFullMask(std::span<const std::uint8_t> full, int exemplarWidth, int exemplarHeight,
                                const std::string& name) {
  checkExemplarSize(exemplarWidth, exemplarHeight, "feature mask");
  if (full.size() != static_cast<std::size_t>(exemplarWidth) * static_cast<std::size_t>(exemplarHeight))
    fail("feature '{}': mask has {} entries, expected {}×{}", name, full.size(), exemplarWidth, exemplarHeight);
  int x0 = exemplarWidth, y0 = exemplarHeight, x1 = -1, y1 = -1;
  for (int y = 0; y < exemplarHeight; ++y)
    for (int x = 0; x < exemplarWidth; ++x)
      if (full[static_cast<std::size_t>(y) * exemplarWidth + x])
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  FeatureMask feature;
  feature.name = name;
  if (x1 < 0) return feature;  // empty: the 0×0 box at (0, 0)
  feature.x = x0, feature.y = y0;
  feature.width = x1 - x0 + 1, feature.height = y1 - y0 + 1;
  feature.mask.assign(static_cast<std::size_t>(feature.width) * feature.height, 0);
  for (int y = 0; y < feature.height; ++y)
    for (int x = 0; x < feature.width; ++x)
      feature.mask[static_cast<std::size_t>(y) * feature.width + x] =
          full[static_cast<std::size_t>(y + y0) * exemplarWidth + x + x0] ? 1 : 0;
  return feature;
}

std::vector<std::uint8_t> fullMask(const FeatureMask& feature, int exemplarWidth, int exemplarHeight) {
  checkExemplarSize(exemplarWidth, exemplarHeight, "feature mask");
  checkMask(feature);
  std::vector<std::uint8_t> full(static_cast<std::size_t>(exemplarWidth) * exemplarHeight, 0);
  if (feature.width == 0 || feature.height == 0) return full;
  if (feature.x < 0 || feature.y < 0 || feature.x + feature.width > exemplarWidth ||
      feature.y + feature.height > exemplarHeight)
    fail("feature '{}': box ({}, {}) {}×{} does not fit the {}×{} exemplar", feature.name, feature.x, feature.y,
         feature.width, feature.height, exemplarWidth, exemplarHeight);
  for (int y = 0; y < feature.height; ++y)
    for (int x = 0; x < feature.width; ++x)
      full[static_cast<std::size_t>(y + feature.y) * exemplarWidth + x + feature.x] =
          feature.mask[static_cast<std::size_t>(y) * feature.width + x] ? 1 : 0;
  return full;
}

FeatureMask paintFeature(FeatureMask feature, int cx, int cy, int radius, bool add, int exemplarWidth,
                         int exemplarHeight) {
  if (radius < 0) fail("paint feature '{}': radius {} must be ≥ 0", feature.name, radius);
  std::vector<std::uint8_t> full = fullMask(feature, exemplarWidth, exemplarHeight);
  const auto r2 = static_cast<std::int64_t>(radius) * radius;
  for (int y = std::max(0, cy - radius); y <= std::min(exemplarHeight - 1, cy + radius); ++y)
    for (int x = std::max(0, cx - radius); x <= std::min(exemplarWidth - 1, cx + radius); ++x) {
      const std::int64_t dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy <= r2) full[static_cast<std::size_t>(y) * exemplarWidth + x] = add ? 1 : 0;
    }
  return featureFromFullMask(full, exemplarWidth, exemplarHeight, feature.name);
}

FeatureMask dilateFeature(FeatureMask feature, int exemplarWidth, int exemplarHeight) {
  const std::vector<std::uint8_t> full = fullMask(feature, exemplarWidth, exemplarHeight);
  std::vector<std::uint8_t> grown = full;
  const int w = exemplarWidth, h = exemplarHeight;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto in = [&](int px, int py) {
        return px >= 0 && py >= 0 && px < w && py < h && full[static_cast<std::size_t>(py) * w + px];
      };
      if (in(x - 1, y) || in(x + 1, y) || in(x, y - 1) || in(x, y + 1)) grown[static_cast<std::size_t>(y) * w + x] = 1;
    }
  return featureFromFullMask(grown, w, h, feature.name);
}

FeatureMask erodeFeature(FeatureMask feature) {
  if (feature.width == 0 || feature.height == 0) return feature;
  checkMask(feature);
  // Erosion never leaves the box: work in the box's own frame.
  const int w = feature.width, h = feature.height;
  std::vector<std::uint8_t> shrunk(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      shrunk[static_cast<std::size_t>(y) * w + x] =
          feature.contains(x, y) && feature.contains(x - 1, y) && feature.contains(x + 1, y) &&
          feature.contains(x, y - 1) && feature.contains(x, y + 1);
  FeatureMask boxed = featureFromFullMask(shrunk, w, h, feature.name);
  if (boxed.width > 0) boxed.x += feature.x, boxed.y += feature.y;
  return boxed;
}

FeatureMask largestComponent(FeatureMask feature) {
  if (feature.width == 0 || feature.height == 0) return feature;
  checkMask(feature);
  const int w = feature.width, h = feature.height;
  std::vector<std::uint8_t> box(feature.mask.size());
  for (std::size_t i = 0; i < box.size(); ++i) box[i] = feature.mask[i] ? 1 : 0;
  std::vector<int> labels;
  const int count = labelComponents(box, w, h, labels);
  if (count <= 1) return feature;
  std::vector<std::int64_t> sizes(static_cast<std::size_t>(count) + 1, 0);
  for (int l : labels) ++sizes[static_cast<std::size_t>(l)];
  int best = 1;
  for (int l = 2; l <= count; ++l)
    if (sizes[static_cast<std::size_t>(l)] > sizes[static_cast<std::size_t>(best)]) best = l;
  for (std::size_t i = 0; i < box.size(); ++i) box[i] = labels[i] == best ? 1 : 0;
  FeatureMask boxed = featureFromFullMask(box, w, h, feature.name);
  boxed.x += feature.x, boxed.y += feature.y;
  return boxed;
}

FeatureMask componentAt(FeatureMask feature, int x, int y) {
  checkMask(feature);
  const int bx = x - feature.x, by = y - feature.y;
  if (!feature.contains(bx, by)) {
    FeatureMask empty;
    empty.name = feature.name;
    return empty;
  }
  std::vector<std::uint8_t> box(feature.mask.size());
  for (std::size_t i = 0; i < box.size(); ++i) box[i] = feature.mask[i] ? 1 : 0;
  std::vector<int> labels;
  labelComponents(box, feature.width, feature.height, labels);
  const int label = labels[static_cast<std::size_t>(by) * feature.width + bx];
  for (std::size_t i = 0; i < box.size(); ++i) box[i] = labels[i] == label ? 1 : 0;
  FeatureMask boxed = featureFromFullMask(box, feature.width, feature.height, feature.name);
  boxed.x += feature.x, boxed.y += feature.y;
  return boxed;
}

}  // namespace btf::engine
