// Device-side data of the Vulkan renderer (gpu_render_data.h).
#include "compute/gpu_render_data.h"

#include "engine/sh/rotation.h"
#include "engine/util/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace btf::compute {
namespace {

constexpr int kMaxGpuBands = 8;  // SH_MAX_BANDS of shaders/sh_basis.glsl

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

template <typename T>
Buffer uploadVector(Context& context, const std::vector<T>& data) {
  return uploadStorage(context, data.data(), data.size() * sizeof(T));
}

void pushLight(std::vector<float>& out, const Eigen::Vector3d& a, bool point, const Eigen::Vector3d& power, int bit) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(a[k]));
  out.push_back(point ? 1.0f : 0.0f);
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(power[k]));
  out.push_back(static_cast<float>(bit));
}

}  // namespace

Buffer uploadStorage(Context& context, const void* data, std::size_t bytes) {
  Buffer buffer = createBuffer(context, std::max<std::size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               MemoryUse::Device);
  try {
    if (bytes > 0) uploadBuffer(context, buffer, data, bytes);
  } catch (...) {
    destroyBuffer(context, buffer);
    throw;
  }
  return buffer;
}

GpuSurface uploadSurface(Context& context, const engine::RenderSurface& surface) {
  if (surface.triangleCount() == 0) fail("GPU renderer: a render surface has no triangles");
  GpuSurface out;
  out.triangleCount = static_cast<std::uint32_t>(surface.triangleCount());
  out.tilesPerCell = surface.tilesPerCell;
  try {
    out.vertices = uploadVector(context, surface.vertices);
    out.indices = uploadVector(context, surface.indices);
    out.triangles = uploadVector(context, surface.triangles);
    out.cellTable = uploadVector(context, surface.cellTable);
    out.cells = uploadVector(context, surface.cells);
  } catch (...) {
    destroySurface(context, out);
    throw;
  }
  return out;
}

void destroySurface(const Context& context, GpuSurface& surface) {
  for (Buffer* b : {&surface.vertices, &surface.indices, &surface.triangles, &surface.cellTable, &surface.cells})
    destroyBuffer(context, *b);
}

GpuTileSet uploadTileSet(Context& context, const engine::TileLibrary& tiles) {
  const engine::BtfelTable& table = tiles.table;
  if (tiles.lightBands() > kMaxGpuBands || tiles.viewBands() > kMaxGpuBands)
    fail("GPU renderer: tile set with {} light and {} view bands; the shaders support up to {}", tiles.lightBands(),
         tiles.viewBands(), kMaxGpuBands);
  GpuTileSet out;
  out.tileSize = tiles.tileSize();
  out.lightBands = tiles.lightBands();
  out.viewBands = tiles.viewBands();
  out.indexBytes = table.indexBytes();
  try {
    // Rows of k_v values padded to whole words (btf_shading.glsl); padding
    // has scale and offset 0, so it adds nothing.
    const int kl = out.lightBands * out.lightBands, kv = out.viewBands * out.viewBands;
    const int padded = (kv + 3) / 4 * 4, rows = 3 * kl;
    const std::size_t entries = table.sources.size();
    std::vector<std::uint8_t> values(entries * idx(rows * padded), 0);
    for (std::size_t e = 0; e < entries; ++e)
      for (int r = 0; r < rows; ++r)
        std::memcpy(values.data() + (e * idx(rows) + idx(r)) * idx(padded),
                    table.values.data() + (e * idx(rows) + idx(r)) * idx(kv), idx(kv));
    out.values = uploadVector(context, values);
    if (out.indexBytes == 2) {
      std::vector<std::uint16_t> narrow(table.indices.begin(), table.indices.end());
      out.indices = uploadVector(context, narrow);
    } else {
      out.indices = uploadVector(context, table.indices);
    }
    std::vector<float> quantization(2 * idx(rows * padded), 0.0f);
    for (int r = 0; r < rows; ++r)
      for (int j = 0; j < kv; ++j) {
        quantization[idx(r * padded + j)] = table.quantization.scale[idx(r * kv + j)];
        quantization[idx((rows + r) * padded + j)] = table.quantization.offset[idx(r * kv + j)];
      }
    out.quantization = uploadVector(context, quantization);
  } catch (...) {
    destroyTileSet(context, out);
    throw;
  }
  return out;
}

void destroyTileSet(const Context& context, GpuTileSet& tiles) {
  for (Buffer* b : {&tiles.values, &tiles.indices, &tiles.quantization}) destroyBuffer(context, *b);
}

PackedLights packLights(const engine::PreparedLights& lights, int objectCount) {
  PackedLights out;
  out.perVertex.resize(static_cast<std::size_t>(objectCount));
  int bit = 0;
  for (const engine::PreparedLocalLight& l : lights.local) {
    pushLight(out.lights, l.point ? l.position : l.direction, l.point, l.power, l.shadows ? bit++ : -1);
    ++out.lightCount;
  }
  for (const engine::PreparedSampledEnvironment& env : lights.sampledEnvironments)
    for (const engine::DirectionalLight& l : env.lights) {
      pushLight(out.lights, l.direction, false, l.irradiance, bit++);
      ++out.lightCount;
    }
  out.shadowedLights = bit;
  for (const engine::PreparedShEnvironment& env : lights.shEnvironments) {
    if (env.bands < 1 || env.bands > kMaxGpuBands)
      fail("GPU renderer: environment light {} has {} SH bands; the shaders support 1..{}", env.sceneLight, env.bands,
           kMaxGpuBands);
    const int ke = env.bands * env.bands;
    BTF_CHECK(env.coefficients.rows() == ke);
    const bool perVertex = env.rotation == engine::ShRotationMode::PerVertex;
    const auto coeffOffset = static_cast<std::uint32_t>(out.envData.size());
    for (int j = 0; j < ke; ++j)
      for (int ch = 0; ch < 3; ++ch) out.envData.push_back(static_cast<float>(env.coefficients(j, ch)));
    const auto aOffset = static_cast<std::uint32_t>(out.envData.size());
    const auto stride = static_cast<std::uint32_t>(env.autocorrelation.cols());
    for (Eigen::Index i = 0; i < env.autocorrelation.rows(); ++i)
      for (Eigen::Index j = 0; j < env.autocorrelation.cols(); ++j)
        out.envData.push_back(static_cast<float>(env.autocorrelation(i, j)));
    std::uint32_t vertexOffset = 0;
    if (perVertex) {
      if (env.perVertex.size() != static_cast<std::size_t>(objectCount))
        fail("GPU renderer: per-vertex environment light {} has arrays for {} objects, the scene has {}",
             env.sceneLight, env.perVertex.size(), objectCount);
      // Offsets differ per object only if earlier environments differ in size;
      // every object's buffer gets this environment at the same offset.
      std::size_t longest = 0;
      for (const std::vector<float>& o : out.perVertex) longest = std::max(longest, o.size());
      vertexOffset = static_cast<std::uint32_t>(longest);
      for (int o = 0; o < objectCount; ++o) {
        std::vector<float>& dst = out.perVertex[static_cast<std::size_t>(o)];
        dst.resize(longest, 0.0f);
        const std::vector<float>& src = env.perVertex[static_cast<std::size_t>(o)];
        dst.insert(dst.end(), src.begin(), src.end());
      }
    }
    const std::uint32_t header[8] = {static_cast<std::uint32_t>(env.bands), coeffOffset, aOffset, stride,
                                     perVertex ? 1u : 0u, vertexOffset, 0, 0};
    out.envHeaders.insert(out.envHeaders.end(), header, header + 8);
    ++out.envCount;
  }
  return out;
}

std::vector<float> shRotationTable() {
  // Rx(90°): y → z, z → −y.
  Eigen::Matrix3d rx;
  rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::MatrixXd d = engine::shRotation(kMaxGpuBands, rx);
  std::vector<float> table;
  for (int l = 0; l < kMaxGpuBands; ++l) {
    BTF_CHECK(table.size() == static_cast<std::size_t>(l * (4 * l * l - 1) / 3));
    for (int r = 0; r < 2 * l + 1; ++r)
      for (int k = 0; k < 2 * l + 1; ++k) table.push_back(static_cast<float>(d(l * l + r, l * l + k)));
  }
  return table;
}

}  // namespace btf::compute
