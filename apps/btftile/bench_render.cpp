// btftile bench render: what rendering accuracy costs in time (paper §4.2,
// §5.4; issue #5 acceptance, issue #6 render stage).
//
//   accuracy   the frequency-domain environment (p = c(v)ᵀ A R c_e) at 3, 4
//              and 5 SH bands, per-pixel and per-vertex rotation, against a
//              Monte Carlo reference without shadows; the importance-sampled
//              environment (Spherical Q2-tree, Wan et al. 2005, and median
//              cut, Debevec 2005) at 16, 50 and 200 directional lights with
//              Embree shadows against a Monte Carlo reference with shadows.
//              The references (environment_reference.h, 4096 samples per
//              pixel) are evaluated on a pixel stride so they stay affordable;
//              relative RMSE is over those pixels.
//   end-to-end the 640×480 dressed bunny under 50 Q2-tree lights with shadows:
//              loading, lights, raster, rays, shading, tone map and PNG.
//   effects    the same scene with each effect alone and all together, with
//              the plan's passes and the counters (BVH builds, rays), so a
//              reader sees that effects a scene does not ask for cost nothing.
//
// Inputs are made here: a synthetic preset (64² exemplar) compressed and
// synthesized into a small Surface96 tile set (w 32, h 8), the bunny of
// ../shared/data/meshes dressed with ~300 cells (procedural three-holes when
// the shared data is absent), lit by grace.hdr (else the procedural sky).
// They are kept in the output folder and reused by later runs.
#include "apps/btftile/bench.h"
#include "apps/btftile/fit_backends.h"
#include "engine/btf/synthetic.h"
#include "engine/codec/compressor.h"
#include "engine/codec/shbtf.h"
#include "engine/mesh/mesh_io.h"
#include "engine/mesh/procedural.h"
#include "engine/render/camera.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/effect_plan.h"
#include "engine/render/environment_reference.h"
#include "engine/render/scene_data.h"
#include "engine/render/tone_map.h"
#include "engine/synth/btftiles_file.h"
#include "engine/synth/tile_synthesis.h"
#include "engine/tiling/dressing.h"
#include "engine/tiling/dressing_file.h"
#include "engine/util/error.h"
#include "engine/util/resources.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#ifdef BTFTILE_HAS_GPU
#include "compute/context.h"
#include "compute/gpu_renderer.h"
#endif

namespace btf::app {
namespace {

namespace fs = std::filesystem;
using engine::PassKind;

constexpr int kExemplarSize = 64;
constexpr int kTileSize = 32;
constexpr int kEdgeHeight = 8;
constexpr int kReferenceSamples = 4096;

fs::path sharedDataDir() { return fs::path(defaultBenchMeshDir()).parent_path(); }

// The tile set of `preset` at `bands` × `bands` SH bands, made once into `out`.
fs::path benchTileSet(const fs::path& out, const std::string& preset, int bands, bool quiet) {
  const fs::path path = out / fmt::format("render_{}_{}b.btftiles", preset, bands);
  if (fs::exists(path)) return path;
  if (!quiet) fmt::print(stderr, "bench render: making the {} tile set ({} bands)\n", preset, bands);
  const engine::DirectionSet dirs = engine::DirectionSet::byName("ubo2003");
  const engine::SyntheticSource source(
      engine::SyntheticBtf::fromSpec({{"preset", preset}, {"size", kExemplarSize}, {"seed", 1}}), dirs, dirs);
  engine::CompressOptions compress;
  compress.lightBands = compress.viewBands = bands;
  compress.quiet = true;
  const fs::path shbtf = out / fmt::format("render_{}_{}b.shbtf", preset, bands);
  const std::unique_ptr<engine::FitBackend> fit = makeFitBackend("cpu", true);
  engine::compressBtf(source, shbtf, compress, *fit);
  const engine::RotatedExemplars exemplars(engine::Exemplar::fromShBtf(engine::loadShBtf(shbtf)), bands, bands);
  fs::remove(shbtf);
  engine::TileSynthesisOptions synth;
  synth.set = engine::TileSet::Surface96;
  synth.tileSize = kTileSize;
  synth.edgeHeight = kEdgeHeight;
  synth.patchSize = kTileSize;
  synth.refinePatches = 1;
  synth.quiet = true;
  const engine::SynthesizedTileSet tiles = engine::synthesizeTiles(exemplars, synth);
  engine::saveBtfTiles(path, tiles, exemplars, {{"preset", preset}, {"bench", "render"}});
  return path;
}

// The dressed bench mesh: bunny.obj when the shared data is there, else the
// procedural three-holes; made once into `out`.
fs::path benchDressing(const fs::path& out, std::string& meshName, bool quiet) {
  const fs::path bunny = fs::path(defaultBenchMeshDir()) / "bunny.obj";
  const bool shared = fs::exists(bunny);
  meshName = shared ? "bunny" : "procedural:three-holes";
  const fs::path path = out / (shared ? "render_bunny.btfdress" : "render_three-holes.btfdress");
  if (fs::exists(path)) return path;
  if (!quiet) fmt::print(stderr, "bench render: dressing {}\n", meshName);
  engine::DressOptions options;
  options.targetCells = 300;
  options.tiling = {engine::TileSet::Surface96, engine::kDefaultWangColours, 7};
  const engine::TriangleMesh mesh = shared ? engine::loadMesh(bunny) : engine::makeThreeHoles(40);
  engine::saveDressing(path, engine::dressMesh(mesh, options, meshName).dressing);
  return path;
}

struct BenchScene {
  std::string preset, mesh, environment;
  engine::Scene scene;  // one object, no lights
};

BenchScene benchScene(const fs::path& out, const std::string& preset, int bands, int width, int height, bool quiet) {
  BenchScene b;
  b.preset = preset;
  engine::SceneObject object;
  object.dressing = benchDressing(out, b.mesh, quiet);
  object.mesh = b.mesh;
  object.tileSets = {benchTileSet(out, preset, bands, quiet)};
  b.scene.objects.push_back(object);
  b.scene.output.width = width;
  b.scene.output.height = height;
  const fs::path grace = sharedDataDir() / "env" / "grace.hdr";
  b.environment = fs::exists(grace) ? "grace.hdr" : "sky";
  return b;
}

engine::SceneLight environmentLight(const BenchScene& b) {
  engine::SceneLight light;
  light.type = engine::LightType::Environment;
  if (b.environment == "sky")
    light.builtinSky = true;
  else
    light.map = sharedDataDir() / "env" / b.environment;
  return light;
}

// One renderer for many frames of one SceneData: the CPU reference, or the
// Vulkan renderer with its context and uploads made once (not timed per frame).
class BenchRenderer {
public:
  BenchRenderer(const engine::SceneData& data, const std::string& device) : data_(data), gpu_(device == "gpu") {
    if (device != "cpu" && device != "gpu") fail("--device: '{}' is not cpu or gpu", device);
#ifdef BTFTILE_HAS_GPU
    if (gpu_) {
      compute::ContextOptions options;
      options.graphics = true;
      compute::Result<std::unique_ptr<compute::Context>> context = compute::Context::create(options);
      if (!context) fail("no usable Vulkan device: {}", context.error());
      context_ = std::move(context.value());
      renderer_ = std::make_unique<compute::GpuRenderer>(*context_, data);
    }
#else
    if (gpu_) fail("this btftile was built without the Vulkan renderer (BTFTILE_GPU=OFF)");
#endif
  }

  // Lights prepared and the frame rendered; seconds of both in totalSeconds.
  engine::RenderResult render(const engine::RenderPlan& plan, const engine::CameraView& camera) {
    Stopwatch clock;
    engine::RenderStats stats;
    const engine::PreparedLights lights = engine::prepareLights(data_, plan, stats);
    engine::RenderResult result;
#ifdef BTFTILE_HAS_GPU
    if (gpu_) {
      result = renderer_->render(camera, plan, lights);
      result.stats.add(stats);
    }
#endif
    if (!gpu_) result = engine::renderCpu(data_, plan, lights, camera, stats);
    result.stats.totalSeconds = clock.seconds();
    return result;
  }

private:
  const engine::SceneData& data_;
  bool gpu_ = false;
#ifdef BTFTILE_HAS_GPU
  std::unique_ptr<compute::Context> context_;
  std::unique_ptr<compute::GpuRenderer> renderer_;
#endif
};

// A renderer for `device`, or null (with a note) when it cannot be made.
std::unique_ptr<BenchRenderer> tryRenderer(const engine::SceneData& data, const std::string& device, bool quiet) {
  try {
    return std::make_unique<BenchRenderer>(data, device);
  } catch (const Error& e) {
    if (device == "cpu") throw;
    if (!quiet) fmt::print(stderr, "bench render: {} rows skipped: {}\n", device, e.what());
    return nullptr;
  }
}

double raysSeconds(const engine::RenderStats& s) { return s.time(PassKind::Bvh) + s.time(PassKind::ShadowRays); }
double shadingSeconds(const engine::RenderStats& s) {
  return s.time(PassKind::Local) + s.time(PassKind::ShEnvironment) + s.time(PassKind::SampledShading);
}
double lightsSeconds(const engine::RenderStats& s) {
  return s.time(PassKind::ShProject) + s.time(PassKind::SampleLights);
}

struct AccuracyVariant {
  std::string method;  // sh-per-pixel, sh-per-vertex, q2tree, median-cut
  int bands = 0;       // SH methods
  int lights = 0;      // sampled methods
};

std::vector<AccuracyVariant> accuracyVariants() {
  std::vector<AccuracyVariant> v;
  for (const char* m : {"sh-per-pixel", "sh-per-vertex"})
    for (int bands : {3, 4, 5}) v.push_back({m, bands, 0});
  for (const char* m : {"q2tree", "median-cut"})
    for (int lights : {16, 50, 200}) v.push_back({m, 0, lights});
  return v;
}

void applyVariant(engine::SceneLight& light, const AccuracyVariant& v) {
  const bool sampled = v.lights > 0;
  light.shadows = sampled;
  if (sampled) {
    light.sampler = v.method == "q2tree" ? engine::EnvSampler::Q2Tree : engine::EnvSampler::MedianCut;
    light.samples = v.lights;
  } else {
    light.shBands = v.bands;
    light.shRotation = v.method == "sh-per-vertex" ? engine::ShRotationMode::PerVertex : engine::ShRotationMode::PerPixel;
  }
}

int tileBands(const BenchRenderArgs& args) { return args.quick ? 4 : 5; }

struct ImageSize {
  int width, height;
};
ImageSize accuracySize(const BenchRenderArgs& args) {
  if (args.width > 0 && args.height > 0) return {args.width, args.height};
  return args.quick ? ImageSize{160, 120} : ImageSize{320, 240};
}

const std::vector<std::string> kAccuracyColumns = {
    "case",     "preset",    "mesh",       "environment", "width",    "height",   "device",  "method",
    "bands",    "lights",    "shadows",    "rel_rmse",    "seconds",  "raster_s", "rays_s",  "shading_s",
    "lights_s", "tonemap_s", "load_s",     "ref_spp",     "ref_stride", "ref_s",  "covered_pixels", "shadow_rays"};

// Accuracy rows of one preset: both references, then every variant per device.
void accuracyRows(Table& table, const BenchRenderArgs& args, const std::string& preset, bool quiet) {
  const ImageSize size = accuracySize(args);
  const BenchScene b = benchScene(args.out, preset, tileBands(args), size.width, size.height, quiet);
  engine::Scene scene = b.scene;
  scene.lights = {environmentLight(b)};
  engine::SceneData data = engine::loadSceneData(scene, true);
  const engine::CameraView camera =
      engine::makeCameraView(data.scene.camera, data.mesh.positions, size.width, size.height);
  engine::EnvironmentReferenceOptions ro;
  ro.samplesPerPixel = kReferenceSamples;
  ro.pixelStride = args.quick ? 8 : 4;
  if (!quiet)
    fmt::print(stderr, "bench render: {} Monte Carlo references ({} spp, stride {})\n", preset, ro.samplesPerPixel,
               ro.pixelStride);
  const engine::EnvironmentReference unshadowed = engine::renderEnvironmentReference(data, 0, camera, ro);
  ro.shadows = true;
  const engine::EnvironmentReference shadowed = engine::renderEnvironmentReference(data, 0, camera, ro);
  for (const std::string& device : args.devices) {
    const std::unique_ptr<BenchRenderer> renderer = tryRenderer(data, device, quiet);
    if (!renderer) continue;
    for (const AccuracyVariant& v : accuracyVariants()) {
      applyVariant(data.scene.lights[0], v);
      const engine::RenderPlan plan = engine::planRender(data.scene);
      const engine::RenderResult r = renderer->render(plan, camera);
      const engine::EnvironmentReference& ref = v.lights > 0 ? shadowed : unshadowed;
      const double rmse = engine::relativeRmse(r.radiance, ref);
      const engine::RenderStats& s = r.stats;
      if (!quiet)
        fmt::print(stderr, "bench render: {} {} {} bands {} lights {}: rel RMSE {:.4f} in {:.3f} s\n", preset, device,
                   v.method, v.bands, v.lights, rmse, s.totalSeconds);
      table.addRow({std::string("accuracy"), preset, b.mesh, b.environment, static_cast<long long>(size.width),
                    static_cast<long long>(size.height), device, v.method, static_cast<long long>(v.bands),
                    static_cast<long long>(v.lights), static_cast<long long>(v.lights > 0), rmse, s.totalSeconds,
                    s.time(PassKind::Raster), raysSeconds(s), shadingSeconds(s), lightsSeconds(s), 0.0, 0.0,
                    static_cast<long long>(ref.samplesPerPixel), static_cast<long long>(ro.pixelStride), ref.seconds,
                    static_cast<long long>(s.coveredPixels), static_cast<long long>(s.shadowRays)});
    }
  }
}

// The end-to-end rows: a fresh load, lights, render and PNG per device.
void endToEndRows(Table& table, const BenchRenderArgs& args, const std::string& preset, bool quiet) {
  const ImageSize size = args.quick ? ImageSize{320, 240} : ImageSize{640, 480};
  const BenchScene b = benchScene(args.out, preset, tileBands(args), size.width, size.height, quiet);
  engine::Scene scene = b.scene;
  engine::SceneLight light = environmentLight(b);
  applyVariant(light, {"q2tree", 0, 50});
  scene.lights = {light};
  for (const std::string& device : args.devices) {
    Stopwatch total;
    const engine::SceneData data = engine::loadSceneData(scene, true);
    const double load = total.seconds();
    const std::unique_ptr<BenchRenderer> renderer = tryRenderer(data, device, quiet);
    if (!renderer) continue;
    const double setup = total.seconds() - load;  // GPU: context, pipelines, uploads
    const engine::RenderPlan plan = engine::planRender(data.scene);
    const engine::CameraView camera =
        engine::makeCameraView(data.scene.camera, data.mesh.positions, size.width, size.height);
    engine::RenderResult r = renderer->render(plan, camera);
    Stopwatch toneMap;
    engine::writeRender(fs::path(args.out) / fmt::format("render_e2e_{}_{}.png", preset, device), r.radiance,
                        data.scene.output);
    engine::RenderStats& s = r.stats;
    s.time(PassKind::ToneMap) += toneMap.seconds();
    s.time(PassKind::Raster) += setup;
    const double seconds = total.seconds();
    if (!quiet)
      fmt::print(stderr,
                 "bench render: end to end {}×{} {} {}: {:.2f} s (load {:.2f}, raster {:.2f}, rays {:.2f}, "
                 "shading {:.2f})\n",
                 size.width, size.height, preset, device, seconds, load, s.time(PassKind::Raster), raysSeconds(s),
                 shadingSeconds(s));
    table.addRow({std::string("end-to-end"), preset, b.mesh, b.environment, static_cast<long long>(size.width),
                  static_cast<long long>(size.height), device, std::string("q2tree"), 0LL, 50LL, 1LL, 0.0, seconds,
                  s.time(PassKind::Raster), raysSeconds(s), shadingSeconds(s), lightsSeconds(s),
                  s.time(PassKind::ToneMap), load, 0LL, 0LL, 0.0, static_cast<long long>(s.coveredPixels),
                  static_cast<long long>(s.shadowRays)});
  }
}

// The lights of the effects table, placed from the mesh's bounding box.
struct EffectLights {
  engine::SceneLight point, directional, shEnvironment, sampledEnvironment, shadowedPoint;
};

EffectLights effectLights(const BenchScene& b, const engine::TriangleMesh& mesh) {
  Eigen::Vector3d lo = mesh.positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double radius = 0.5 * (hi - lo).norm();
  EffectLights e;
  e.point.type = engine::LightType::Point;
  e.point.position = 0.5 * (lo + hi) + radius * Eigen::Vector3d(1.0, 2.0, 1.5);
  e.point.intensity = Eigen::Vector3d::Constant(8 * radius * radius);
  e.shadowedPoint = e.point;
  e.shadowedPoint.shadows = true;
  e.directional.type = engine::LightType::Directional;
  e.directional.direction = Eigen::Vector3d(-0.4, 1.0, 0.6).normalized();
  e.shEnvironment = environmentLight(b);
  applyVariant(e.shEnvironment, {"sh-per-pixel", 5, 0});
  e.sampledEnvironment = environmentLight(b);
  applyVariant(e.sampledEnvironment, {"q2tree", 0, 50});
  return e;
}

std::string passNames(const engine::RenderPlan& plan) {
  std::string names;
  for (const engine::PlannedPass& p : plan.passes) {
    if (!names.empty()) names += '+';
    names += passKindName(p.kind);
  }
  return names;
}

}  // namespace

Table benchRenderTable(const BenchRenderArgs& args, bool quiet) {
  if (args.presets.empty()) fail("--presets: no preset given");
  fs::create_directories(args.out);
  Table table(kAccuracyColumns);
  for (const std::string& preset : args.presets) accuracyRows(table, args, preset, quiet);
  endToEndRows(table, args, args.presets.front(), quiet);
  return table;
}

Table benchEffectsTable(const BenchRenderArgs& args, bool quiet) {
  if (args.presets.empty()) fail("--presets: no preset given");
  fs::create_directories(args.out);
  const ImageSize size = accuracySize(args);
  const BenchScene b = benchScene(args.out, args.presets.front(), tileBands(args), size.width, size.height, quiet);
  engine::Scene scene = b.scene;
  // Every effect's light loaded once; each row keeps the subset it needs.
  {
    const EffectLights e = effectLights(b, engine::loadDressing(scene.objects[0].dressing).mesh);
    scene.lights = {e.point, e.directional, e.shEnvironment, e.sampledEnvironment, e.shadowedPoint};
  }
  const engine::SceneData all = engine::loadSceneData(scene, true);
  const engine::CameraView camera = engine::makeCameraView(all.scene.camera, all.mesh.positions, size.width, size.height);
  struct Effect {
    std::string name;
    std::vector<int> lights;  // indices into scene.lights
  };
  const std::vector<Effect> effects = {{"point light", {0}},
                                       {"directional light", {1}},
                                       {"SH environment (5 bands)", {2}},
                                       {"sampled environment, shadows (q2tree 50)", {3}},
                                       {"point light, shadows", {4}},
                                       {"all together", {0, 1, 2, 3, 4}}};
  Table table({"effect", "mesh", "environment", "width", "height", "device", "seconds", "passes", "pass_list",
               "bvh_builds", "primary_bvh_builds", "sh_projections", "sampled_lights", "primary_rays", "shadow_rays",
               "raster_s", "rays_s", "shading_s", "lights_s"});
  for (const std::string& device : args.devices) {
    engine::SceneData data = all;
    for (const Effect& effect : effects) {
      data.scene.lights.clear();
      data.environments.clear();
      for (int i : effect.lights) {
        data.scene.lights.push_back(all.scene.lights[static_cast<std::size_t>(i)]);
        data.environments.push_back(all.environments[static_cast<std::size_t>(i)]);
      }
      // A fresh renderer per row (its setup not timed): the GPU renderer keeps
      // its shadow BVH across frames, which would hide the builds a row needs.
      const std::unique_ptr<BenchRenderer> renderer = tryRenderer(data, device, quiet);
      if (!renderer) break;
      const engine::RenderPlan plan = engine::planRender(data.scene);
      const engine::RenderResult r = renderer->render(plan, camera);
      const engine::RenderStats& s = r.stats;
      if (!quiet)
        fmt::print(stderr, "bench render: effects {} {}: {:.3f} s, {} BVH builds, {} shadow rays\n", device,
                   effect.name, s.totalSeconds, s.bvhBuilds, s.shadowRays);
      table.addRow({effect.name, b.mesh, b.environment, static_cast<long long>(size.width),
                    static_cast<long long>(size.height), device, s.totalSeconds,
                    static_cast<long long>(plan.passes.size()), passNames(plan), static_cast<long long>(s.bvhBuilds),
                    static_cast<long long>(s.primaryBvhBuilds), static_cast<long long>(s.shProjections),
                    static_cast<long long>(s.sampledLights), static_cast<long long>(s.primaryRays),
                    static_cast<long long>(s.shadowRays), s.time(PassKind::Raster), raysSeconds(s), shadingSeconds(s),
                    lightsSeconds(s)});
    }
  }
  return table;
}

namespace {

void runBenchRender(const BenchRenderArgs& args, const GlobalOptions& global) {
  const fs::path out(args.out);
  Stopwatch clock;
  const Table accuracy = benchRenderTable(args, global.quiet);
  fmt::print("render accuracy and cost (rel_rmse vs Monte Carlo, {} spp):\n{}", kReferenceSamples, accuracy.toText());
  accuracy.write(out / "render");
  const Table effects = benchEffectsTable(args, global.quiet);
  fmt::print("render effects:\n{}", effects.toText());
  effects.write(out / "render_effects");
  if (!global.quiet)
    fmt::print(stderr, "bench render: {} and {} written in {:.1f} s\n", (out / "render.csv").string(),
               (out / "render_effects.csv").string(), clock.seconds());
}

// "WxH" → width, height (both ≥ 8).
void parseSize(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    width = std::stoi(text.substr(0, x));
    height = std::stoi(text.substr(x + 1));
  } catch (const std::exception&) {
    fail("--size: '{}' is not WxH (e.g. 320x240)", text);
  }
  if (width < 8 || height < 8) fail("--size: '{}' is smaller than 8x8", text);
}

}  // namespace

void addBenchRender(CLI::App& bench, const GlobalOptions& global, Action& action) {
  auto args = std::make_shared<BenchRenderArgs>();
  auto size = std::make_shared<std::string>();
  auto* cmd = bench.add_subcommand(
      "render",
      "Rendering benchmark: SH environment at 3/4/5 bands (per-pixel and per-vertex rotation) and\n"
      "Q2-tree / median-cut at 16/50/200 lights with shadows against Monte Carlo references\n"
      "(relative RMSE and seconds), the 640×480 end-to-end frame (raster / rays / shading), and\n"
      "the effects table (each effect alone and all together: seconds, passes, BVH builds, rays).");
  cmd->add_flag("--quick", args->quick, "Smaller images, sparser references, 4-band tiles, 320×240 end to end");
  cmd->add_option("--out", args->out, "Folder for render.csv/.json, render_effects.csv/.json and the inputs")
      ->capture_default_str();
  cmd->add_option("--size", *size, "Accuracy and effects image size WxH (default 320x240, quick 160x120)");
  cmd->add_option("--device", args->devices, "cpu, gpu or both (comma-separated; gpu skipped when unavailable)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--presets", args->presets, "Synthetic presets of the tile sets (the first one for end to end)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->callback([args, size, &global, &action] {
    action = [args, size, &global] {
      if (!size->empty()) parseSize(*size, args->width, args->height);
      runBenchRender(*args, global);
    };
  });
}

}  // namespace btf::app
