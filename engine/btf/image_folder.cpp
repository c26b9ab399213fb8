// Reader and writer of UBO2003/UTIA image-folder BTFs (see image_folder.h).
#include "engine/btf/image_folder.h"

#include "engine/util/srgb.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>

namespace btf::engine {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string formatAngle(double deg) {
  const double rounded = std::round(deg);
  if (std::abs(deg - rounded) < 1e-6) return fmt::format("{:03d}", static_cast<int>(rounded));
  return fmt::format("{:05.1f}", deg);
}

std::string dirLabel(const Direction& d) { return fmt::format("({}°, {}°)", d.thetaDeg, d.phiDeg); }

// Sorted by θ then φ in [0, 360): the ring order of the UBO sets.
bool ringLess(const Direction& a, const Direction& b) {
  auto wrap = [](double p) { return p - 360.0 * std::floor(p / 360.0); };
  if (std::abs(a.thetaDeg - b.thetaDeg) > 1e-9) return a.thetaDeg < b.thetaDeg;
  return wrap(a.phiDeg) < wrap(b.phiDeg) - 1e-9;
}

// Unique directions in ring order; named after a standard set they equal.
DirectionSet collectSet(std::vector<Direction> dirs) {
  std::sort(dirs.begin(), dirs.end(), ringLess);
  std::vector<Direction> unique;
  for (const auto& d : dirs) {
    if (!unique.empty() && DirectionSet("", {unique.back()}).find(d, 1e-6) == 0) continue;
    unique.push_back(d);
  }
  for (const DirectionSet& standard : {DirectionSet::ubo2003(), DirectionSet::ubo2014()}) {
    if (standard.size() != unique.size()) continue;
    bool all = true;
    for (const auto& d : unique) all = all && standard.find(d) >= 0;
    if (all) return DirectionSet(standard.name(), std::move(unique));
  }
  return DirectionSet("folder", std::move(unique));
}

}  // namespace

bool isBtfImageFile(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".exr";
}

std::optional<UboImageName> parseUboImageName(const std::string& fileName, const std::string& folder) {
  static const std::string num = R"((-?\d+(?:\.\d+)?))";
  static const std::regex full("(?:^|[ _])tl" + num + "[ _]+pl" + num + "[ _]+tv" + num + "[ _]+pv" + num + "$",
                               std::regex::icase);
  static const std::regex lightOnly("(?:^|[ _])tl" + num + "[ _]+pl" + num + "$", std::regex::icase);
  static const std::regex viewFolder("^tv" + num + "[ _]+pv" + num + "$", std::regex::icase);
  const std::string stem = fs::path(fileName).stem().string();
  std::smatch m;
  if (std::regex_search(stem, m, full))
    return UboImageName{{std::stod(m[1]), std::stod(m[2])}, {std::stod(m[3]), std::stod(m[4])}};
  std::smatch f;
  if (std::regex_search(stem, m, lightOnly) && std::regex_match(folder, f, viewFolder))
    return UboImageName{{std::stod(m[1]), std::stod(m[2])}, {std::stod(f[1]), std::stod(f[2])}};
  return std::nullopt;
}

std::string uboImageName(const Direction& light, const Direction& view, const std::string& extension) {
  auto phi = [](double p) {
    const double w = p - 360.0 * std::floor(p / 360.0);
    return w >= 359.95 ? 0.0 : w;
  };
  return fmt::format("tl{}_pl{}_tv{}_pv{}{}", formatAngle(light.thetaDeg), formatAngle(phi(light.phiDeg)),
                     formatAngle(view.thetaDeg), formatAngle(phi(view.phiDeg)), extension);
}

std::unique_ptr<ImageFolderSource> ImageFolderSource::open(const fs::path& folder, std::uint64_t memoryBudget) {
  std::unique_ptr<ImageFolderSource> s(new ImageFolderSource);
  s->folder_ = folder;
  struct Entry {
    fs::path file;
    UboImageName angles;
  };
  std::vector<Entry> entries;
  auto scan = [&](const fs::path& dir, const std::string& folderName) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      if (fs::is_directory(file) || !isBtfImageFile(file)) continue;
      auto angles = parseUboImageName(file.filename().string(), folderName);
      if (!angles)
        fail("BTF folder {}: cannot parse light/view angles from image name {} (expected e.g. "
             "'tl015_pl060_tv000_pv000.png' or 'tl015 pl060 tv000 pv000.jpg')", folder.string(), file.string());
      entries.push_back({file, *angles});
    }
  };
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) fail("BTF folder {} is not a folder", folder.string());
  scan(folder, "");
  std::vector<fs::path> subfolders;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_directory()) subfolders.push_back(e.path());
  std::sort(subfolders.begin(), subfolders.end());
  for (const auto& sub : subfolders) scan(sub, sub.filename().string());
  if (entries.empty()) fail("BTF folder {}: no .jpg/.png/.exr images found", folder.string());

  std::vector<Direction> lights, views;
  for (const auto& e : entries) {
    lights.push_back(e.angles.light);
    views.push_back(e.angles.view);
  }
  s->lights_ = collectSet(lights);
  s->views_ = collectSet(views);
  const std::size_t nl = s->lights_.size(), nv = s->views_.size();
  s->files_.assign(nl * nv, {});
  for (const auto& e : entries) {
    const int l = s->lights_.find(e.angles.light, 1e-6), v = s->views_.find(e.angles.view, 1e-6);
    BTF_CHECK(l >= 0 && v >= 0);
    auto& slot = s->files_[static_cast<std::size_t>(v) * nl + static_cast<std::size_t>(l)];
    if (!slot.empty())
      fail("BTF folder {}: light {} view {} appears twice: {} and {}", folder.string(), dirLabel(e.angles.light),
           dirLabel(e.angles.view), slot.string(), e.file.string());
    slot = e.file;
  }
  // Every view must have the full light set.
  for (std::size_t v = 0; v < nv; ++v) {
    std::size_t have = 0;
    std::size_t firstMissing = nl;
    for (std::size_t l = 0; l < nl; ++l) {
      if (!s->files_[v * nl + l].empty()) ++have;
      else if (firstMissing == nl) firstMissing = l;
    }
    if (have != nl)
      fail("BTF folder {}: view {} has {} lights, expected {} (missing image for light {}, e.g. {})", folder.string(),
           dirLabel(s->views_[v]), have, nl, dirLabel(s->lights_[firstMissing]),
           uboImageName(s->lights_[firstMissing], s->views_[v]));
  }

  // Size and kind from the first image; all others must agree.
  {
    auto in = OIIO::ImageInput::open(s->files_[0].string());
    if (!in) fail("BTF folder {}: cannot read image {}: {}", folder.string(), s->files_[0].string(), OIIO::geterror());
    const auto& spec = in->spec();
    s->width_ = spec.width;
    s->height_ = spec.height;
    const auto base = spec.format.basetype;
    s->linear_ = base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::DOUBLE;
    s->floatData_ = base != OIIO::TypeDesc::UINT8;
  }
  if (s->width_ <= 0 || s->height_ <= 0) fail("BTF folder {}: image {} is empty", folder.string(), s->files_[0].string());
  const std::uint64_t bytesPerSample = s->floatData_ ? 2 : 1;
  const std::uint64_t cacheBytes = static_cast<std::uint64_t>(s->width_) * s->height_ * 3 * nl * nv * bytesPerSample;
  if (cacheBytes <= memoryBudget) s->loadCache();
  return s;
}

void ImageFolderSource::readImageRows(std::size_t index, int y0, int y1, std::vector<float>& rgb) const {
  const fs::path& file = files_[index];
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) fail("BTF folder {}: cannot read image {}: {}", folder_.string(), file.string(), OIIO::geterror());
  const auto& spec = in->spec();
  if (spec.width != width_ || spec.height != height_)
    fail("BTF folder {}: image {} is {}×{}, expected {}×{} like {}", folder_.string(), file.string(), spec.width,
         spec.height, width_, height_, files_[0].filename().string());
  const auto base = spec.format.basetype;
  const bool isFloat = base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::DOUBLE;
  if (isFloat != linear_ || (base == OIIO::TypeDesc::UINT8) == floatData_)
    fail("BTF folder {}: image {} has sample type {} unlike {}: all images must share one sample type",
         folder_.string(), file.string(), spec.format.c_str(), files_[0].filename().string());
  const int nch = spec.nchannels;
  if (nch < 1) fail("BTF folder {}: image {} has no channels", folder_.string(), file.string());
  const int used = nch >= 3 ? 3 : 1;
  const std::size_t pixels = static_cast<std::size_t>(y1 - y0) * width_;
  rgb.resize(pixels * 3);
  auto expand = [&](auto decode, const auto* src) {
    for (std::size_t p = 0; p < pixels; ++p)
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = decode(src[p * used + (used == 3 ? c : 0)]);
  };
  bool ok = true;
  if (isFloat) {
    std::vector<float> buf(pixels * used);
    ok = in->read_scanlines(0, 0, y0, y1, 0, 0, used, OIIO::TypeDesc::FLOAT, buf.data());
    expand([](float v) { return v; }, buf.data());
    for (std::size_t i = 0; i < rgb.size(); ++i)
      if (!std::isfinite(rgb[i]))
        fail("BTF folder {}: image {} has a NaN/Inf sample at pixel ({}, {})", folder_.string(), file.string(),
             (i / 3) % width_, y0 + static_cast<int>(i / 3 / width_));
  } else if (base == OIIO::TypeDesc::UINT8) {
    std::vector<std::uint8_t> buf(pixels * used);
    ok = in->read_scanlines(0, 0, y0, y1, 0, 0, used, OIIO::TypeDesc::UINT8, buf.data());
    const auto& table = srgbDecodeTable();
    expand([&table](std::uint8_t v) { return table[v]; }, buf.data());
  } else {
    std::vector<std::uint16_t> buf(pixels * used);
    ok = in->read_scanlines(0, 0, y0, y1, 0, 0, used, OIIO::TypeDesc::UINT16, buf.data());
    expand([](std::uint16_t v) { return static_cast<float>(srgbToLinear(v / 65535.0)); }, buf.data());
  }
  if (!ok) fail("BTF folder {}: image {} is truncated or unreadable: {}", folder_.string(), file.string(), in->geterror());
}

void ImageFolderSource::loadCache() {
  const std::size_t n = files_.size();
  const std::size_t perImage = static_cast<std::size_t>(width_) * height_ * 3;
  if (floatData_) halves_.resize(n * perImage);
  else codes_.resize(n * perImage);
  std::string error;
#pragma omp parallel for schedule(dynamic)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    try {
      std::vector<float> rgb;
      readImageRows(static_cast<std::size_t>(i), 0, height_, rgb);
      const std::size_t base = static_cast<std::size_t>(i) * perImage;
      if (floatData_) {
        for (std::size_t k = 0; k < perImage; ++k) halves_[base + k] = Eigen::half(rgb[k]);
      } else {
        // Back to codes: exact, since every value came from the 256-entry table.
        for (std::size_t k = 0; k < perImage; ++k) codes_[base + k] = encodeSrgb8(rgb[k]);
      }
    } catch (const Error& e) {
#pragma omp critical
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw Error(error);
  cached_ = true;
}

void ImageFolderSource::readRows(int y0, int y1, float* out) const {
  BTF_CHECK(0 <= y0 && y0 <= y1 && y1 <= height_);
  const std::size_t nl = lights_.size(), nv = views_.size(), column = nl * nv;
  const std::size_t perImage = static_cast<std::size_t>(width_) * height_ * 3;
  const std::size_t pixels = static_cast<std::size_t>(y1 - y0) * width_;
  const auto& table = srgbDecodeTable();
  std::string error;
#pragma omp parallel for schedule(dynamic)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(files_.size()); ++i) {
    const auto index = static_cast<std::size_t>(i);
    // Image (view v, light l) goes to slot v·L + l of every (texel, channel) column.
    float* dst = out + index;
    try {
      if (cached_) {
        const std::size_t base = index * perImage + static_cast<std::size_t>(y0) * width_ * 3;
        for (std::size_t k = 0; k < pixels * 3; ++k)
          dst[k * column] = floatData_ ? static_cast<float>(halves_[base + k]) : table[codes_[base + k]];
      } else {
        std::vector<float> rgb;
        readImageRows(index, y0, y1, rgb);
        for (std::size_t k = 0; k < pixels * 3; ++k) dst[k * column] = rgb[k];
      }
    } catch (const Error& e) {
#pragma omp critical
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw Error(error);
}

std::string ImageFolderSource::description() const {
  return fmt::format("image folder {} ({}, {}×{}, {}×{})", folder_.filename().string(),
                     linear_ ? "float images, linear" : floatData_ ? "16-bit sRGB images" : "8-bit sRGB images", width_, height_, lights_.size(), views_.size());
}

nlohmann::json ImageFolderSource::info() const {
  return {{"kind", "image_folder"}, {"path", folder_.string()}, {"width", width_}, {"height", height_},
          {"lights", lights_.size()}, {"views", views_.size()}, {"light_set", lights_.name()},
          {"view_set", views_.name()}, {"encoding", linear_ ? "linear" : "srgb"}, {"cached", cached_}};
}

// ---------------------------------------------------------------------------

void writeUboFolder(const fs::path& folder, const BtfSource& source, Progress* progress, std::uint64_t memoryBudget) {
  const int w = source.width(), h = source.height();
  const std::size_t nl = source.lights().size(), nv = source.views().size();
  const std::size_t perImage = static_cast<std::size_t>(w) * h * 3;
  const std::size_t viewsPerPass = std::clamp<std::size_t>(memoryBudget / std::max<std::size_t>(perImage * nl, 1), 1, nv);
  const std::size_t rowFloats = source.floatsPerRow();
  const int block = static_cast<int>(std::clamp<std::uint64_t>((256ull << 20) / (rowFloats * 4), 1, static_cast<std::uint64_t>(h)));

  const fs::path target = fs::absolute(folder).lexically_normal();
  if (!fs::exists(target.parent_path())) fail("cannot write {}: folder {} does not exist", folder.string(), target.parent_path().string());
  if (fs::exists(target) && !fs::is_directory(target)) fail("cannot write {}: it exists and is not a folder", folder.string());
  const fs::path temp = target.parent_path() / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid());
  struct TempGuard {
    fs::path path;
    bool keep = false;
    ~TempGuard() {
      std::error_code ignored;
      if (!keep) fs::remove_all(path, ignored);
    }
  } guard{temp};
  fs::remove_all(temp);
  fs::create_directories(temp);

  std::vector<std::uint8_t> codes;
  std::vector<float> rows(rowFloats * static_cast<std::size_t>(block));
  for (std::size_t v0 = 0; v0 < nv; v0 += viewsPerPass) {
    const std::size_t v1 = std::min(nv, v0 + viewsPerPass);
    const std::size_t images = (v1 - v0) * nl;
    codes.assign(images * perImage, 0);
    for (int y0 = 0; y0 < h; y0 += block) {
      const int y1 = std::min(h, y0 + block);
      source.readRows(y0, y1, rows.data());
      const std::size_t pixels = static_cast<std::size_t>(y1 - y0) * w;
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < static_cast<std::int64_t>(pixels * 3); ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const float* column = rows.data() + kk * nl * nv;
        const std::size_t dst = static_cast<std::size_t>(y0) * w * 3 + kk;
        for (std::size_t img = 0; img < images; ++img) codes[img * perImage + dst] = encodeSrgb8(column[v0 * nl + img]);
      }
    }
    std::string error;
#pragma omp parallel for schedule(dynamic)
    for (std::int64_t img = 0; img < static_cast<std::int64_t>(images); ++img) {
      const std::size_t v = v0 + static_cast<std::size_t>(img) / nl, l = static_cast<std::size_t>(img) % nl;
      const fs::path file = temp / uboImageName(source.lights()[l], source.views()[v]);
      auto out = OIIO::ImageOutput::create(file.string());
      const OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
      const bool ok = out && out->open(file.string(), spec) &&
                      out->write_image(OIIO::TypeDesc::UINT8, codes.data() + static_cast<std::size_t>(img) * perImage) &&
                      out->close();
      if (!ok) {
#pragma omp critical
        if (error.empty()) error = fmt::format("cannot write {}: {}", file.string(), out ? out->geterror() : OIIO::geterror());
      }
      if (progress) progress->advance();
    }
    if (!error.empty()) throw Error(error);
  }

  // Swap into place: the old folder (if any) is moved aside first, removed last.
  std::error_code ec;
  fs::path old;
  if (fs::exists(target)) {
    old = target.parent_path() / fmt::format(".{}.old-{}", target.filename().string(), ::getpid());
    fs::rename(target, old, ec);
    if (ec) fail("cannot write {}: cannot move the existing folder aside: {}", folder.string(), ec.message());
  }
  fs::rename(temp, target, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target, ec);
    fail("cannot write {}: rename failed: {}", folder.string(), ec.message());
  }
  guard.keep = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace btf::engine
