#pragma once
// Error report of a compression run, measured on an evenly spaced subset of
// texels: reconstruction error at every training direction (float and
// quantized coefficients) and, for synthetic inputs, at held-out (light, view)
// pairs against the generator's exact values. Deterministic: per-texel sums
// are reduced in texel order.
#include "engine/btf/btf_source.h"
#include "engine/codec/coefficient_store.h"
#include "engine/codec/compressor.h"
#include "engine/codec/quantize.h"
#include "engine/codec/shbtf.h"

#include <vector>

namespace btf::engine {

struct CompressEvaluation {
  ErrorReport train;
  ErrorReport heldOut;
  int texels = 0;
  double peakValue = 0;
};

CompressEvaluation evaluateCompression(const BtfSource& source, const CoefficientStore& store,
                                       const LayerQuantization& quantization, const ShBtfShape& shape,
                                       const CompressOptions& options);

// `count` (light, view) pairs drawn uniformly in solid angle on the cap
// θ <= maxThetaDeg, from `seed` (same seed, same pairs on every platform).
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> heldOutPairs(int count, double maxThetaDeg,
                                                                      std::uint64_t seed);

}  // namespace btf::engine
