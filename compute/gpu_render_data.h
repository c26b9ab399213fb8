#pragma once
// The device-side data of the Vulkan renderer (compute/gpu_renderer.h; paper
// §4.2): what is uploaded once per scene (each object's RenderSurface arrays,
// each tile set's BTFel table) and what is packed per frame (lights, SH
// environments, the SH rotation table), in the layouts that
// shaders/render_shade.comp.glsl, render_surface.glsl, btf_shading.glsl and
// sh_rotation.glsl read. Uploads are byte copies of the engine arrays
// (RenderVertex etc. are std430-compatible), so the GPU locates surface
// points from exactly the numbers the CPU reference uses.
#include "compute/buffer.h"
#include "compute/context.h"
#include "engine/render/render_surface.h"
#include "engine/render/scene_data.h"
#include "engine/synth/btftiles_file.h"

#include <cstdint>
#include <vector>

namespace btf::compute {

// A RenderSurface on the device (storage buffers, read-only after upload).
struct GpuSurface {
  Buffer vertices, indices, triangles, cellTable, cells;
  std::uint32_t triangleCount = 0;
  int tilesPerCell = 1;
};

// Throws btf::Error if the surface is empty (no triangles).
GpuSurface uploadSurface(Context& context, const engine::RenderSurface& surface);
void destroySurface(const Context& context, GpuSurface& surface);

// A tile set's BTFel table on the device: uint8 values with every (channel,
// j_l) row of k_v values padded to whole words (so the shader reads 4 at a
// time), index maps as uint16 (when indexBytes() is 2) or uint32, then scale
// and offset in the same padded layer order (padding 0).
struct GpuTileSet {
  Buffer values, indices, quantization;
  int tileSize = 0, lightBands = 0, viewBands = 0, indexBytes = 4;
};

// Throws btf::Error if the library's bands exceed the shaders' limit (8).
GpuTileSet uploadTileSet(Context& context, const engine::TileLibrary& tiles);
void destroyTileSet(const Context& context, GpuTileSet& tiles);

// Per-frame light data in the shader's layout (render_shade.comp.glsl).
struct PackedLights {
  std::vector<float> lights;              // 8 floats per light (local first, then sampled environment lights)
  std::vector<std::uint32_t> envHeaders;  // 8 words per SH environment
  std::vector<float> envData;             // c_e and autocorrelation matrices
  // Per object: the per-vertex arrays of every per-vertex environment, in
  // environment order (offsets in envHeaders[5]).
  std::vector<std::vector<float>> perVertex;
  int lightCount = 0, envCount = 0;
  int shadowedLights = 0;  // bits per pixel in the visibility mask
};

// Visibility bits: shadowed local lights in order, then every sampled
// environment light in order (PreparedLights::shadowedLights()). Throws
// btf::Error for an environment with more than 8 bands.
PackedLights packLights(const engine::PreparedLights& lights, int objectCount);

// The table of sh_rotation.glsl: per band l = 0..7 the (2l+1)² block of
// X₊ = shRotation(8, Rx(90°)), row-major, at offset l(4l² − 1)/3 (680 floats).
std::vector<float> shRotationTable();

// Creates a storage buffer holding `bytes` (at least 16 bytes, so empty data
// still binds) and uploads them.
Buffer uploadStorage(Context& context, const void* data, std::size_t bytes);

}  // namespace btf::compute
