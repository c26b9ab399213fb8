#pragma once
// A BTF to read: any of the supported inputs behind one interface.
//
// Values are linear outgoing radiance under a distant light of unit irradiance
// perpendicular to the light (so cos θ_l is included), RGB. Every view shares
// one light set (the readers reject files where it does not).
#include "engine/btf/directions.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace btf::engine {

class SyntheticBtf;

class BtfSource {
public:
  virtual ~BtfSource() = default;

  virtual int width() const = 0;
  virtual int height() const = 0;
  int channels() const { return 3; }
  virtual const DirectionSet& lights() const = 0;
  virtual const DirectionSet& views() const = 0;

  // Reads texel rows [y0, y1) into `out`, floats in the layout
  //   out[(((y - y0) * width + x) * channels + c) * V * L + v * L + l]
  // (light fastest: each (texel, channel, view) is one contiguous column of L
  // samples, ready for the fit over lights). Throws btf::Error naming the file
  // and problem on truncated data or NaN/Inf samples.
  virtual void readRows(int y0, int y1, float* out) const = 0;

  // Whether readRange works: sources that can read any run of the readRows
  // stream cheaply (one seek), so a consumer may read a few texel-channels at
  // a time into cache-sized buffers instead of whole row blocks.
  virtual bool readsRanges() const { return false; }
  // Floats [first, first + count) of the readRows stream of ALL rows (row y
  // starts at y · floatsPerRow()), same errors as readRows. Thread-safe.
  // Precondition: readsRanges().
  virtual void readRange(std::uint64_t first, std::uint64_t count, float* out) const;

  // One line for reports: "raw container wrinkles.btfraw (8-bit sRGB, 64×64, 81×81)".
  virtual std::string description() const = 0;
  // The generator model, when the data came from `btftile gen` (ground truth at
  // any direction); null otherwise.
  virtual std::shared_ptr<const SyntheticBtf> synthetic() const { return nullptr; }
  // Fields for `btftile info --json`.
  virtual nlohmann::json info() const = 0;

  std::uint64_t floatsPerRow() const {
    return static_cast<std::uint64_t>(width()) * channels() * lights().size() * views().size();
  }
};

// Opens any supported input, detecting its kind from the content: a folder of
// UBO2003/UTIA-style images, a Bonn .btf (FMF/DFMF signatures), or the raw
// container (.btfraw). `memoryBudget` (bytes) bounds what a reader may cache.
// Throws btf::Error naming the path and what is wrong.
std::unique_ptr<BtfSource> openBtf(const std::filesystem::path& path, std::uint64_t memoryBudget);

}  // namespace btf::engine
