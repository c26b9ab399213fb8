// The .btfraw container (format in raw_btf.h): streamed writer and pread reader.
#include "engine/btf/raw_btf.h"

#include "engine/util/srgb.h"
#include "engine/btf/synthetic.h"
#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <Eigen/Core>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

namespace btf::engine {
namespace {

constexpr char kMagic[8] = {'B', 'T', 'F', 'R', 'A', 'W', '0', '1'};
constexpr std::uint64_t kAlignment = 64;
constexpr const char* kLayout = "y x c view light";
static_assert(sizeof(Eigen::half) == 2);

nlohmann::json directionsJson(const DirectionSet& set) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : set.directions()) list.push_back({d.thetaDeg, d.phiDeg});
  return list;
}

DirectionSet directionsFromJson(const nlohmann::json& list, const std::string& name,
                                const std::string& file, const char* field) {
  if (!list.is_array() || list.empty()) fail("file {}: bad header: '{}' must be a non-empty array", file, field);
  std::vector<Direction> dirs;
  for (const auto& e : list) {
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
      fail("file {}: bad header: '{}' entries must be [theta, phi] in degrees", file, field);
    dirs.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  return DirectionSet(name, std::move(dirs));
}

std::uint64_t dataOffsetFor(std::uint64_t jsonBytes) {
  const std::uint64_t raw = sizeof(kMagic) + 4 + jsonBytes;
  return (raw + kAlignment - 1) / kAlignment * kAlignment;
}

int rowsPerBlock(std::uint64_t floatsPerRow, std::uint64_t budget, int height) {
  const std::uint64_t rowBytes = std::max<std::uint64_t>(floatsPerRow * sizeof(float), 1);
  return static_cast<int>(std::clamp<std::uint64_t>(budget / rowBytes, 1, static_cast<std::uint64_t>(height)));
}

void checkFinite(const float* data, std::size_t n, const std::filesystem::path& path, int y0) {
  // |x| ≤ FLT_MAX is false exactly for NaN and ±Inf, and vectorises.
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) bad |= !(std::abs(data[i]) <= FLT_MAX);
  if (!bad) return;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(data[i]))
      fail("cannot write {}: sample {} of row block starting at row {} is {}", path.string(), i, y0,
           data[i]);
}

}  // namespace

std::string sampleTypeName(SampleType type) {
  switch (type) {
    case SampleType::U8: return "u8";
    case SampleType::F16: return "f16";
    case SampleType::F32: return "f32";
  }
  return "?";
}

SampleType parseSampleType(const std::string& name, const std::string& what) {
  if (name == "u8") return SampleType::U8;
  if (name == "f16") return SampleType::F16;
  if (name == "f32") return SampleType::F32;
  fail("{}: unknown sample type '{}' (expected u8, f16 or f32)", what, name);
}

int sampleBytes(SampleType type) {
  return type == SampleType::U8 ? 1 : type == SampleType::F16 ? 2 : 4;
}

std::uint64_t rawWriteProgressTotal(int height, const RawWriteOptions& options) {
  const bool maxPass = options.sampleType == SampleType::U8 && !options.u8Scale;
  return static_cast<std::uint64_t>(height) * (maxPass ? 2 : 1);
}

void writeRawBtf(const std::filesystem::path& path, int width, int height, const DirectionSet& lights,
                 const DirectionSet& views, const RowProducer& rows, const RawWriteOptions& options,
                 Progress* progress) {
  BTF_CHECK(width > 0 && height > 0 && lights.size() > 0 && views.size() > 0);
  const std::uint64_t floatsPerRow = static_cast<std::uint64_t>(width) * 3 * lights.size() * views.size();
  const int block = rowsPerBlock(floatsPerRow, options.memoryBudget, height);
  std::vector<float> buffer(floatsPerRow * static_cast<std::uint64_t>(block));

  AtomicFile file(path);  // first, so a bad output path fails before any work

  // u8: the peak value maps to code 255, so nothing clips and dark values keep
  // as many codes as the data allow.
  float scale = 1;
  if (options.sampleType == SampleType::U8) {
    if (options.u8Scale) {
      scale = *options.u8Scale;
      if (!(scale > 0) || !std::isfinite(scale)) fail("cannot write {}: u8 scale {} must be positive", path.string(), scale);
    } else {
      float peak = 0;
      for (int y0 = 0; y0 < height; y0 += block) {
        const int y1 = std::min(height, y0 + block);
        const std::size_t n = floatsPerRow * static_cast<std::uint64_t>(y1 - y0);
        rows(y0, y1, buffer.data());
        checkFinite(buffer.data(), n, path, y0);
#pragma omp parallel for schedule(static) reduction(max : peak)
        for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) peak = std::max(peak, buffer[static_cast<std::size_t>(i)]);
        if (progress) progress->advance(static_cast<std::uint64_t>(y1 - y0));
      }
      scale = peak > 0 ? peak : 1.0f;
    }
  }

  nlohmann::json header = {
      {"format", "btfraw"}, {"version", 1},
      {"width", width}, {"height", height}, {"channels", 3},
      {"sample", sampleTypeName(options.sampleType)},
      {"encoding", options.sampleType == SampleType::U8 ? "srgb" : "linear"},
      {"scale", scale}, {"layout", kLayout},
      {"light_set", lights.name()}, {"lights", directionsJson(lights)},
      {"view_set", views.name()}, {"views", directionsJson(views)}};
  if (!options.synthetic.is_null()) header["synthetic"] = options.synthetic;
  const std::string json = header.dump();
  const std::uint64_t offset = dataOffsetFor(json.size());

  file.write(kMagic, sizeof(kMagic));
  const std::uint32_t jsonLength = static_cast<std::uint32_t>(json.size());
  file.write(&jsonLength, sizeof(jsonLength));  // x86-64: already little-endian
  file.writeString(json);
  file.writeString(std::string(offset - sizeof(kMagic) - 4 - json.size(), ' '));

  const float inverseScale = 1.0f / scale;
  std::vector<std::uint8_t> bytes(buffer.size() * static_cast<std::size_t>(sampleBytes(options.sampleType)));
  for (int y0 = 0; y0 < height; y0 += block) {
    const int y1 = std::min(height, y0 + block);
    const std::size_t n = floatsPerRow * static_cast<std::uint64_t>(y1 - y0);
    rows(y0, y1, buffer.data());
    checkFinite(buffer.data(), n, path, y0);
    switch (options.sampleType) {
      case SampleType::U8: {
        const auto ptr = bytes.data();
        const Srgb8Encoder& encode = Srgb8Encoder::instance();
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i)
          ptr[i] = encode(buffer[static_cast<std::size_t>(i)] * inverseScale);
        file.write(bytes.data(), n);
        break;
      }
      case SampleType::F16: {
        auto* h = reinterpret_cast<Eigen::half*>(bytes.data());
        bool overflow = false;
#pragma omp parallel for schedule(static) reduction(|| : overflow)
        for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
          h[i] = Eigen::half(buffer[static_cast<std::size_t>(i)]);
          overflow = overflow || !std::isfinite(static_cast<float>(h[i]));
        }
        if (overflow) fail("cannot write {}: a sample exceeds the f16 range (65504); use --samples f32", path.string());
        file.write(bytes.data(), n * 2);
        break;
      }
      case SampleType::F32: file.write(buffer.data(), n * sizeof(float)); break;
    }
    if (progress) progress->advance(static_cast<std::uint64_t>(y1 - y0));
  }
  file.commit();
}

void writeRawBtf(const std::filesystem::path& path, const BtfSource& source,
                 const RawWriteOptions& options, Progress* progress) {
  RawWriteOptions o = options;
  if (o.synthetic.is_null())
    if (auto s = source.synthetic()) o.synthetic = s->spec();
  writeRawBtf(path, source.width(), source.height(), source.lights(), source.views(),
              [&source](int y0, int y1, float* out) { source.readRows(y0, y1, out); }, o, progress);
}

void writeRawBtf(const std::filesystem::path& path, const BtfSource& source, SampleType type,
                 Progress* progress) {
  RawWriteOptions options;
  options.sampleType = type;
  writeRawBtf(path, source, options, progress);
}

// ---------------------------------------------------------------------------

bool looksLikeRawBtf(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char magic[sizeof(kMagic)] = {};
  const bool ok = ::pread(fd, magic, sizeof(magic), 0) == static_cast<ssize_t>(sizeof(magic)) &&
                  std::memcmp(magic, kMagic, sizeof(kMagic)) == 0;
  ::close(fd);
  return ok;
}

RawBtfSource::~RawBtfSource() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<RawBtfSource> RawBtfSource::open(const std::filesystem::path& path) {
  std::unique_ptr<RawBtfSource> s(new RawBtfSource);
  const std::string file = path.string();
  s->path_ = path;
  s->fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (s->fd_ < 0) fail("cannot open {}: {}", file, std::strerror(errno));
  struct stat st {};
  if (::fstat(s->fd_, &st) != 0) fail("cannot open {}: {}", file, std::strerror(errno));
  const std::uint64_t fileBytes = static_cast<std::uint64_t>(st.st_size);

  char prefix[sizeof(kMagic) + 4];
  if (fileBytes < sizeof(prefix) || ::pread(s->fd_, prefix, sizeof(prefix), 0) != static_cast<ssize_t>(sizeof(prefix)))
    fail("file {}: truncated: too short for a .btfraw header", file);
  if (std::memcmp(prefix, kMagic, sizeof(kMagic)) != 0) fail("file {}: not a .btfraw file (bad magic)", file);
  std::uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, prefix + sizeof(kMagic), 4);
  if (sizeof(prefix) + static_cast<std::uint64_t>(jsonLength) > fileBytes)
    fail("file {}: truncated: header says {} bytes of JSON, the file has {} bytes", file, jsonLength, fileBytes);
  std::string json(jsonLength, '\0');
  if (::pread(s->fd_, json.data(), jsonLength, sizeof(prefix)) != static_cast<ssize_t>(jsonLength))
    fail("file {}: truncated while reading the header", file);

  nlohmann::json& h = s->header_;
  try {
    h = nlohmann::json::parse(json);
    s->width_ = h.at("width").get<int>();
    s->height_ = h.at("height").get<int>();
    if (h.at("channels").get<int>() != 3) fail("file {}: bad header: channels must be 3", file);
    if (h.at("layout").get<std::string>() != kLayout)
      fail("file {}: bad header: layout '{}', expected '{}'", file, h.at("layout").get<std::string>(), kLayout);
    s->type_ = parseSampleType(h.at("sample").get<std::string>(), "file " + file + ": header field 'sample'");
    const std::string encoding = h.at("encoding").get<std::string>();
    if (encoding != "srgb" && encoding != "linear")
      fail("file {}: bad header: encoding '{}' (expected srgb or linear)", file, encoding);
    if (encoding == "srgb" && s->type_ != SampleType::U8)
      fail("file {}: bad header: srgb encoding needs u8 samples", file);
    s->srgb_ = encoding == "srgb";
    s->scale_ = h.at("scale").get<float>();
    s->lights_ = directionsFromJson(h.at("lights"), h.value("light_set", std::string("file")), file, "lights");
    s->views_ = directionsFromJson(h.at("views"), h.value("view_set", std::string("file")), file, "views");
  } catch (const nlohmann::json::exception& e) {
    fail("file {}: bad header: {}", file, e.what());
  }
  if (s->width_ <= 0 || s->height_ <= 0 || s->width_ > 65536 || s->height_ > 65536)
    fail("file {}: bad header: size {}×{}", file, s->width_, s->height_);
  if (!(s->scale_ > 0) || !std::isfinite(s->scale_)) fail("file {}: bad header: scale {} must be positive", file, s->scale_);

  s->dataOffset_ = dataOffsetFor(jsonLength);
  const std::uint64_t dataBytes = static_cast<std::uint64_t>(s->height_) * s->floatsPerRow() *
                                  static_cast<std::uint64_t>(sampleBytes(s->type_));
  const std::uint64_t expected = s->dataOffset_ + dataBytes;
  if (fileBytes < expected)
    fail("file {}: truncated: {} bytes, expected {} for {}×{} texels × {} views × {} lights ({})", file,
         fileBytes, expected, s->width_, s->height_, s->views_.size(), s->lights_.size(),
         sampleTypeName(s->type_));
  if (fileBytes > expected)
    fail("file {}: {} trailing bytes after the samples (expected {} bytes)", file, fileBytes - expected, expected);
  return s;
}

void RawBtfSource::readRows(int y0, int y1, float* out) const {
  BTF_CHECK(0 <= y0 && y0 <= y1 && y1 <= height_);
  readRange(floatsPerRow() * static_cast<std::uint64_t>(y0), floatsPerRow() * static_cast<std::uint64_t>(y1 - y0), out);
}

void RawBtfSource::readRange(std::uint64_t first, std::uint64_t n, float* out) const {
  BTF_CHECK(first + n <= floatsPerRow() * static_cast<std::uint64_t>(height_));
  const std::uint64_t bytesPer = static_cast<std::uint64_t>(sampleBytes(type_));
  // f32 lands in `out` directly; narrower samples are read into the tail of
  // `out` (they take fewer bytes) and expanded front to back, so no extra buffer.
  auto* base = reinterpret_cast<std::uint8_t*>(out);
  std::uint8_t* raw = base + n * sizeof(float) - n * bytesPer;
  std::uint64_t done = 0;
  const std::uint64_t total = n * bytesPer;
  const std::uint64_t offset = dataOffset_ + first * bytesPer;
  const std::uint64_t perTexel = 3 * views_.size() * lights_.size();
  auto texelName = [&](std::uint64_t i) {
    const std::uint64_t texel = (first + i) / perTexel;
    return fmt::format("({}, {})", texel % static_cast<std::uint64_t>(width_), texel / static_cast<std::uint64_t>(width_));
  };
  while (done < total) {
    const std::uint64_t chunk = std::min<std::uint64_t>(total - done, 1ull << 30);
    const ssize_t got = ::pread(fd_, raw + done, chunk, static_cast<off_t>(offset + done));
    if (got < 0) fail("cannot read {}: {}", path_.string(), std::strerror(errno));
    if (got == 0) fail("file {}: truncated while reading texel {}", path_.string(), texelName(done / bytesPer));
    done += static_cast<std::uint64_t>(got);
  }
  switch (type_) {
    case SampleType::U8: {
      // Front to back is safe: out[i] (4 bytes at 4i) never overtakes raw[j>i] at 3n+j.
      const auto& table = srgbDecodeTable();
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint8_t code = raw[i];
        out[i] = (srgb_ ? table[code] : code / 255.0f) * scale_;
      }
      return;
    }
    case SampleType::F16: {
      for (std::uint64_t i = 0; i < n; ++i) {
        Eigen::half h;
        std::memcpy(&h, raw + 2 * i, 2);
        out[i] = static_cast<float>(h) * scale_;
      }
      break;
    }
    case SampleType::F32:
      if (scale_ != 1.0f)
        for (std::uint64_t i = 0; i < n; ++i) out[i] *= scale_;
      break;
  }
  for (std::uint64_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i]))
      fail("file {}: sample at texel {} is {} (NaN/Inf in the data)", path_.string(), texelName(i), out[i]);
}

std::string RawBtfSource::description() const {
  const char* kind = type_ == SampleType::U8 ? (srgb_ ? "8-bit sRGB" : "8-bit linear")
                     : type_ == SampleType::F16 ? "half float" : "float";
  return fmt::format("raw container {} ({}, {}×{}, {}×{})", path_.filename().string(), kind, width_,
                     height_, lights_.size(), views_.size());
}

std::shared_ptr<const SyntheticBtf> RawBtfSource::synthetic() const {
  if (!header_.contains("synthetic")) return nullptr;
  std::lock_guard lock(syntheticMutex_);
  if (!synthetic_) {
    try {
      synthetic_ = SyntheticBtf::fromSpec(header_.at("synthetic"));
    } catch (const Error& e) {
      fail("file {}: bad 'synthetic' header: {}", path_.string(), e.what());
    }
  }
  return synthetic_;
}

nlohmann::json RawBtfSource::info() const {
  nlohmann::json j = {{"kind", "btfraw"}, {"path", path_.string()}, {"width", width_}, {"height", height_},
                      {"lights", lights_.size()}, {"views", views_.size()}, {"light_set", lights_.name()},
                      {"view_set", views_.name()}, {"sample", sampleTypeName(type_)},
                      {"encoding", srgb_ ? "srgb" : "linear"}, {"scale", scale_}};
  if (header_.contains("synthetic")) j["synthetic"] = header_["synthetic"];
  return j;
}

}  // namespace btf::engine
