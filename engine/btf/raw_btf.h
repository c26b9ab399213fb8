#pragma once
// The project's own raw BTF container (.btfraw): every sample, uncompressed,
// in exactly the BtfSource::readRows layout, so reading a row block is one
// pread and a conversion.
//
//   bytes 0..7    "BTFRAW01"
//   bytes 8..11   uint32 little-endian: length J of the JSON header
//   bytes 12..    J bytes of JSON (fields below), then spaces up to the next
//                 multiple of 64 bytes (the data offset)
//   data          height × width × 3 × views × lights samples ("y x c view light",
//                 light fastest); u8, f16 (IEEE half) or f32, little-endian
//   The file ends exactly after the data.
//
// JSON: {"format":"btfraw","version":1,"width","height","channels":3,
//        "sample":"u8"|"f16"|"f32","encoding":"srgb"|"linear","scale",
//        "layout":"y x c view light","light_set","lights":[[θ°,φ°],…],
//        "view_set","views":[[θ°,φ°],…], optional "synthetic": generator spec}
// Decoding: u8+srgb -> srgbToLinear(v/255)·scale; u8+linear -> v/255·scale;
// f16/f32 -> v·scale (scale is 1 when written by btftile).
#include "engine/btf/btf_source.h"

#include <functional>
#include <mutex>
#include <optional>

namespace btf {
class Progress;
}

namespace btf::engine {

enum class SampleType { U8, F16, F32 };

std::string sampleTypeName(SampleType type);  // "u8" | "f16" | "f32"
// Throws btf::Error naming `what` (e.g. "--samples") for anything else.
SampleType parseSampleType(const std::string& name, const std::string& what);
int sampleBytes(SampleType type);

// Produces texel rows [y0, y1) in the readRows layout (what BtfSource::readRows does).
using RowProducer = std::function<void(int y0, int y1, float* out)>;

struct RawWriteOptions {
  SampleType sampleType = SampleType::U8;
  // Peak linear value mapped to code 255 for u8. Not set: a first pass over the
  // rows finds the maximum (so nothing clips; it costs a second read of the
  // source). The file's "scale" is this value (1 if the data are all zero).
  std::optional<float> u8Scale;
  // Bytes of float rows held at once (the block height follows from it).
  std::uint64_t memoryBudget = 256ull << 20;
  // Stored as "synthetic" in the header (generator ground truth); null: none.
  nlohmann::json synthetic;
};

// Progress units writeRawBtf advances: one per texel row and pass.
std::uint64_t rawWriteProgressTotal(int height, const RawWriteOptions& options);

// Streams the rows into `path` atomically, block by block, so memory stays at
// about options.memoryBudget whatever the BTF size. Throws btf::Error on
// NaN/Inf or negative-infinite samples and on I/O failure. `progress` may be null.
void writeRawBtf(const std::filesystem::path& path, int width, int height, const DirectionSet& lights,
                 const DirectionSet& views, const RowProducer& rows, const RawWriteOptions& options,
                 Progress* progress);
// Convenience: the rows of `source` (its synthetic() spec is stored, if any).
void writeRawBtf(const std::filesystem::path& path, const BtfSource& source, SampleType type,
                 Progress* progress);
void writeRawBtf(const std::filesystem::path& path, const BtfSource& source,
                 const RawWriteOptions& options, Progress* progress);

// Reads a .btfraw with bounded memory: one pread per readRows call.
class RawBtfSource final : public BtfSource {
public:
  // Throws btf::Error naming the file for a bad magic, header, size mismatch
  // ("truncated" / "trailing bytes") or unreadable file.
  static std::unique_ptr<RawBtfSource> open(const std::filesystem::path& path);
  ~RawBtfSource() override;

  int width() const override { return width_; }
  int height() const override { return height_; }
  const DirectionSet& lights() const override { return lights_; }
  const DirectionSet& views() const override { return views_; }
  void readRows(int y0, int y1, float* out) const override;
  bool readsRanges() const override { return true; }
  void readRange(std::uint64_t first, std::uint64_t count, float* out) const override;
  std::string description() const override;
  std::shared_ptr<const SyntheticBtf> synthetic() const override;
  nlohmann::json info() const override;

  SampleType sampleType() const { return type_; }
  float scale() const { return scale_; }

private:
  RawBtfSource() = default;

  std::filesystem::path path_;
  int fd_ = -1;
  int width_ = 0, height_ = 0;
  DirectionSet lights_, views_;
  SampleType type_ = SampleType::U8;
  bool srgb_ = true;
  float scale_ = 1;
  std::uint64_t dataOffset_ = 0;
  nlohmann::json header_;
  // Built on first use: a generator spec can take a second to rebuild.
  mutable std::mutex syntheticMutex_;
  mutable std::shared_ptr<const SyntheticBtf> synthetic_;
};

// True when the first bytes of `path` are the .btfraw magic.
bool looksLikeRawBtf(const std::filesystem::path& path);

}  // namespace btf::engine
