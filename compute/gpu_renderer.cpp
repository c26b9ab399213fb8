// The Vulkan renderer (gpu_renderer.h): raster G-buffer, Embree shadow rays
// from the read-back G-buffer, one fused compute shading pass.
#include "compute/gpu_renderer.h"

#include "compute/commands.h"
#include "compute/gpu_render_data.h"
#include "compute/graphics_pipeline.h"
#include "compute/pipeline.h"
#include "compute/render_target.h"
#include "engine/render/btf_shading.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/ray_caster.h"
#include "engine/util/error.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <limits>

namespace btf::compute {
namespace {

using engine::PassKind;

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr VkFormat kGBufferFormat = VK_FORMAT_R32G32B32A32_UINT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// Push constants of render_gbuffer.vert.glsl.
struct RasterConstants {
  float viewProjection[16];  // column-major
  std::uint32_t object, pad0, pad1, pad2;
};
static_assert(sizeof(RasterConstants) == 80);

// Push constants of render_shade.comp.glsl.
struct ShadeConstants {
  std::uint32_t width, height, object, tileSize;
  std::uint32_t tilesPerCell, lightBands, viewBands, indexBytes;
  std::uint32_t lightCount, envCount, visibilityWords, pad0;
  float eye[4];
};
static_assert(sizeof(ShadeConstants) == 64);

}  // namespace

struct GpuRenderer::Impl {
  Context& context;
  const engine::SceneData& scene;
  std::vector<GpuSurface> surfaces;                // per object
  std::vector<std::vector<GpuTileSet>> tileSets;  // per object, per tile set
  std::vector<int> active;
  GraphicsPipeline raster;
  ComputePipeline shade;
  // Render targets, kept while the size stays.
  std::uint32_t width = 0, height = 0;
  Image2D gbufferImage, depthImage;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  Buffer gbuffer, radiance;
  std::unique_ptr<engine::RayCaster> shadowCaster;
  double sceneRadius = 1;  // engine::sceneRadius, for shadowOrigin
  Buffer rotationTable;  // X₊ of sh_rotation.glsl, uploaded once

  Impl(Context& c, const engine::SceneData& s) : context(c), scene(s) {}

  ~Impl() {
    context.waitIdle();
    destroyTargets();
    destroyBuffer(context, rotationTable);
    for (GpuSurface& g : surfaces) destroySurface(context, g);
    for (std::vector<GpuTileSet>& sets : tileSets)
      for (GpuTileSet& t : sets) destroyTileSet(context, t);
    destroyPipeline(context, raster);
    destroyPipeline(context, shade);
  }

  void destroyTargets() {
    if (framebuffer) vkDestroyFramebuffer(context.device(), framebuffer, nullptr);
    framebuffer = VK_NULL_HANDLE;
    destroyImage2D(context, gbufferImage);
    destroyImage2D(context, depthImage);
    destroyBuffer(context, gbuffer);
    destroyBuffer(context, radiance);
    width = height = 0;
  }

  void ensureTargets(std::uint32_t w, std::uint32_t h) {
    if (w == width && h == height) return;
    destroyTargets();
    gbufferImage = createImage2D(context, w, h, kGBufferFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
    depthImage = createImage2D(context, w, h, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
    const std::array<VkImageView, 2> views{gbufferImage.view, depthImage.view};
    framebuffer = createFramebuffer(context, raster, views, w, h);
    const VkDeviceSize pixels = VkDeviceSize{w} * h;
    gbuffer = createBuffer(context, pixels * sizeof(GBufferTexel), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           MemoryUse::Device);
    radiance = createBuffer(context, pixels * 3 * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            MemoryUse::Device);
    width = w;
    height = h;
  }

  // Records the raster pass and the copy of the G-buffer into `gbuffer`.
  void recordRaster(VkCommandBuffer cmd, const engine::CameraView& camera) {
    VkClearColorValue clear{};  // uint32 zeros: no surface
    beginRenderPass(cmd, raster, framebuffer, width, height, clear);
    RasterConstants constants{};
    const Eigen::Matrix4f vp = camera.viewProjection().cast<float>();
    std::memcpy(constants.viewProjection, vp.data(), sizeof(constants.viewProjection));  // Eigen: column-major
    for (std::size_t o = 0; o < surfaces.size(); ++o) {
      constants.object = static_cast<std::uint32_t>(o);
      bindGraphics(cmd, raster, constants, {surfaces[o].vertices, surfaces[o].indices});
      vkCmdDraw(cmd, 3 * surfaces[o].triangleCount, 1, 0, 0);
    }
    vkCmdEndRenderPass(cmd);  // leaves the G-buffer in TRANSFER_SRC_OPTIMAL
    copyImageToBuffer(cmd, gbufferImage, gbuffer);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
  }

  std::vector<GBufferTexel> rasterAndRead(const engine::CameraView& camera) {
    ensureTargets(static_cast<std::uint32_t>(camera.width), static_cast<std::uint32_t>(camera.height));
    submitAndWait(context, [&](VkCommandBuffer cmd) { recordRaster(cmd, camera); });
    std::vector<GBufferTexel> texels(std::size_t{width} * height);
    readbackBuffer(context, gbuffer, texels.data(), texels.size() * sizeof(GBufferTexel));
    return texels;
  }

  // One bit per (pixel, shadowed light), words per pixel = ⌈bits / 32⌉; the
  // rays of engine::renderCpu (cpu_renderer.cpp): from shadowOrigin, none
  // where the view or the light is below the horizon (the term is 0 there).
  std::vector<std::uint32_t> visibility(const std::vector<GBufferTexel>& texels, const engine::CameraView& camera,
                                        const engine::PreparedLights& lights, int bits, engine::RenderStats& stats) {
    const int words = (bits + 31) / 32;
    std::vector<std::uint32_t> mask(texels.size() * idx(words), 0);
    if (!shadowCaster) {
      const auto start = std::chrono::steady_clock::now();
      shadowCaster = std::make_unique<engine::RayCaster>(scene.mesh);
      sceneRadius = engine::sceneRadius(scene);
      stats.time(PassKind::Bvh) += secondsSince(start);
      ++stats.bvhBuilds;
    }
    const auto start = std::chrono::steady_clock::now();
    const auto pixels = static_cast<std::ptrdiff_t>(texels.size());
    std::uint64_t rays = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : rays)
    for (std::ptrdiff_t p = 0; p < pixels; ++p) {
      const GBufferTexel& g = texels[static_cast<std::size_t>(p)];
      if (g.triangle == 0) continue;
      const engine::SceneObjectData& object = scene.objects[g.object];
      const int tileSize = tileSets[g.object][idx(active[g.object])].tileSize;
      const engine::SurfacePoint point = object.surface.locate(static_cast<int>(g.triangle - 1), g.b1, g.b2, tileSize);
      const Eigen::Vector3d normal = point.normal();
      if (normal.dot((camera.eye - point.position).normalized()) <= 0) continue;  // ViewTexel::visible
      const Eigen::Vector3d origin = engine::shadowOrigin(point, sceneRadius);
      std::uint32_t* out = mask.data() + static_cast<std::size_t>(p) * idx(words);
      int bit = 0;
      auto cast = [&](const Eigen::Vector3d& target, bool toPoint) {
        const engine::ShadowRay ray = engine::shadowRay(origin, normal, toPoint, target);
        if (ray.cast) {
          ++rays;
          if (!shadowCaster->occluded(origin, ray.direction, 0, ray.tMax)) out[bit / 32] |= 1u << (bit % 32);
        }
        ++bit;
      };
      for (const engine::PreparedLocalLight& l : lights.local)
        if (l.shadows) cast(l.point ? l.position : l.direction, l.point);
      for (const engine::PreparedSampledEnvironment& env : lights.sampledEnvironments)
        for (const engine::DirectionalLight& l : env.lights) cast(l.direction, false);
    }
    stats.shadowRays += rays;
    stats.time(PassKind::ShadowRays) += secondsSince(start);
    return mask;
  }

  void recordShading(VkCommandBuffer cmd, const engine::CameraView& camera, const PackedLights& packed,
                     const Buffer& lightBuffer, const Buffer& headerBuffer, const Buffer& envBuffer,
                     const std::vector<Buffer>& perVertex, const Buffer& visibilityBuffer, int visibilityWords) {
    vkCmdFillBuffer(cmd, radiance.buffer, 0, VK_WHOLE_SIZE, 0);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    for (std::size_t o = 0; o < surfaces.size(); ++o) {
      const GpuSurface& s = surfaces[o];
      const GpuTileSet& t = tileSets[o][idx(active[o])];
      ShadeConstants c{};
      c.width = width;
      c.height = height;
      c.object = static_cast<std::uint32_t>(o);
      c.tileSize = static_cast<std::uint32_t>(t.tileSize);
      c.tilesPerCell = static_cast<std::uint32_t>(s.tilesPerCell);
      c.lightBands = static_cast<std::uint32_t>(t.lightBands);
      c.viewBands = static_cast<std::uint32_t>(t.viewBands);
      c.indexBytes = static_cast<std::uint32_t>(t.indexBytes);
      c.lightCount = static_cast<std::uint32_t>(packed.lightCount);
      c.envCount = static_cast<std::uint32_t>(packed.envCount);
      c.visibilityWords = static_cast<std::uint32_t>(visibilityWords);
      for (int k = 0; k < 3; ++k) c.eye[k] = static_cast<float>(camera.eye[k]);
      dispatch(cmd, shade, width, height, c,
               {gbuffer, s.vertices, s.indices, s.triangles, s.cellTable, s.cells, t.values, t.indices,
                t.quantization, lightBuffer, headerBuffer, envBuffer, rotationTable, perVertex[o], visibilityBuffer,
                radiance});
      computeBarrier(cmd);  // the next object's dispatch writes other pixels of the same buffer
    }
    hostReadBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
  }
};

GpuRenderer::GpuRenderer(Context& context, const engine::SceneData& scene)
    : impl_(std::make_unique<Impl>(context, scene)) {
  if (scene.objects.empty()) fail("GPU renderer: the scene has no objects");
  Impl& m = *impl_;
  GraphicsPipelineDesc desc;
  desc.vertexShader = "render_gbuffer.vert";
  desc.fragmentShader = "render_gbuffer.frag";
  desc.colorFormats = {kGBufferFormat};
  desc.depthFormat = kDepthFormat;
  m.raster = createGraphicsPipeline(context, desc);
  m.shade = createComputePipeline(context, "render_shade");
  const std::vector<float> rotation = shRotationTable();
  m.rotationTable = uploadStorage(context, rotation.data(), rotation.size() * sizeof(float));
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const engine::SceneObjectData& object = scene.objects[o];
    try {
      m.surfaces.push_back(uploadSurface(context, object.surface));
      m.tileSets.emplace_back();
      for (const std::shared_ptr<const engine::TileLibrary>& t : object.tileSets)
        m.tileSets.back().push_back(uploadTileSet(context, *t));
    } catch (const Error& e) {
      fail("object {}: {}", o, e.what());
    }
    m.active.push_back(object.activeTileSet);
  }
}

GpuRenderer::~GpuRenderer() = default;

void GpuRenderer::setActiveTileSet(int object, int set) {
  Impl& m = *impl_;
  if (object < 0 || idx(object) >= m.tileSets.size())
    fail("GPU renderer: object {} out of range (the scene has {})", object, m.tileSets.size());
  if (set < 0 || idx(set) >= m.tileSets[idx(object)].size())
    fail("GPU renderer: object {} has {} tile sets, {} asked for", object, m.tileSets[idx(object)].size(), set);
  m.active[idx(object)] = set;
}

int GpuRenderer::activeTileSet(int object) const { return impl_->active.at(idx(object)); }

std::vector<GBufferTexel> GpuRenderer::rasterize(const engine::CameraView& camera) {
  return impl_->rasterAndRead(camera);
}

engine::RenderResult GpuRenderer::render(const engine::CameraView& camera, const engine::RenderPlan& plan,
                                         const engine::PreparedLights& lights) {
  Impl& m = *impl_;
  const auto frameStart = std::chrono::steady_clock::now();
  engine::RenderResult result;
  engine::RenderStats& stats = result.stats;
  for (const engine::PreparedShEnvironment& env : lights.shEnvironments)
    for (std::size_t o = 0; o < m.active.size() && env.rotation == engine::ShRotationMode::PerVertex; ++o)
      if (o >= env.perVertexBands.size() || env.perVertexBands[o] != m.tileSets[o][idx(m.active[o])].lightBands)
        fail("GPU renderer: per-vertex environment light {} was not prepared for the light bands of object {}'s "
             "active tile set ({})",
             env.sceneLight, o, m.tileSets[o][idx(m.active[o])].lightBands);

  auto start = std::chrono::steady_clock::now();
  const std::vector<GBufferTexel> texels = m.rasterAndRead(camera);
  stats.time(PassKind::Raster) += secondsSince(start);
  result.covered.resize(texels.size());
  for (std::size_t p = 0; p < texels.size(); ++p) {
    result.covered[p] = texels[p].triangle != 0 ? 1 : 0;
    stats.coveredPixels += result.covered[p];
  }

  const PackedLights packed = packLights(lights, static_cast<int>(m.surfaces.size()));
  std::vector<std::uint32_t> mask;
  if (packed.shadowedLights > 0) mask = m.visibility(texels, camera, lights, packed.shadowedLights, stats);

  start = std::chrono::steady_clock::now();
  Buffer lightBuffer, headerBuffer, envBuffer, visibilityBuffer;
  std::vector<Buffer> perVertex;
  auto release = [&] {
    for (Buffer* b : {&lightBuffer, &headerBuffer, &envBuffer, &visibilityBuffer}) destroyBuffer(m.context, *b);
    for (Buffer& b : perVertex) destroyBuffer(m.context, b);
  };
  result.radiance = engine::Image(camera.width, camera.height);
  try {
    lightBuffer = uploadStorage(m.context, packed.lights.data(), packed.lights.size() * sizeof(float));
    headerBuffer =
        uploadStorage(m.context, packed.envHeaders.data(), packed.envHeaders.size() * sizeof(std::uint32_t));
    envBuffer = uploadStorage(m.context, packed.envData.data(), packed.envData.size() * sizeof(float));
    visibilityBuffer = uploadStorage(m.context, mask.data(), mask.size() * sizeof(std::uint32_t));
    for (const std::vector<float>& v : packed.perVertex)
      perVertex.push_back(uploadStorage(m.context, v.data(), v.size() * sizeof(float)));
    submitAndWait(m.context, [&](VkCommandBuffer cmd) {
      m.recordShading(cmd, camera, packed, lightBuffer, headerBuffer, envBuffer, perVertex, visibilityBuffer,
                      (packed.shadowedLights + 31) / 32);
    });
    readbackBuffer(m.context, m.radiance, result.radiance.rgb.data(), result.radiance.rgb.size() * sizeof(float));
  } catch (...) {
    release();
    throw;
  }
  release();
  PassKind shading = PassKind::Local;
  for (PassKind k : {PassKind::SampledShading, PassKind::ShEnvironment, PassKind::Local})
    if (plan.has(k)) {
      shading = k;
      break;
    }
  stats.time(shading) += secondsSince(start);
  stats.totalSeconds = secondsSince(frameStart);
  return result;
}

engine::RenderResult renderSceneGpu(const engine::SceneData& scene, const engine::CameraView& camera,
                                    const engine::RenderPlan& plan, const engine::PreparedLights& lights,
                                    const engine::RenderStats& prior) {
  const auto start = std::chrono::steady_clock::now();
  ContextOptions options;
  options.graphics = true;
  Result<std::unique_ptr<Context>> context = Context::create(options);
  if (!context) fail("--device gpu: no usable Vulkan device: {}", context.error());
  GpuRenderer renderer(*context.value(), scene);
  const double setup = secondsSince(start);
  engine::RenderResult result = renderer.render(camera, plan, lights);
  engine::RenderStats& st = result.stats;
  st.time(PassKind::Raster) += setup;
  st.totalSeconds += setup;
  st.add(prior);
  return result;
}

}  // namespace btf::compute
