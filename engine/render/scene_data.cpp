// Loading a scene's files and preparing its lights for a frame (scene_data.h).
#include "engine/render/scene_data.h"

#include "engine/light/environment_sh.h"
#include "engine/light/median_cut.h"
#include "engine/light/procedural_sky.h"
#include "engine/light/q2tree.h"
#include "engine/render/btf_shading.h"
#include "engine/sh/hemisphere.h"
#include "engine/tiling/dressing_file.h"
#include "engine/util/error.h"
#include "engine/util/progress.h"
#include "engine/util/resources.h"

#include <Eigen/Geometry>

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numbers>

namespace btf::engine {
namespace {

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

void checkTilesFit(const TileLibrary& tiles, const Dressing& dressing, const std::string& tilesName,
                   const std::string& dressingName) {
  if (tiles.colours != dressing.tiling.colours)
    fail("{}: tile set has {} Wang colours, but dressing {} was tiled with {}", tilesName, tiles.colours,
         dressingName, dressing.tiling.colours);
  int maxId = -1;
  for (const CellTile& c : dressing.cellTiles) maxId = std::max(maxId, c.tileId);
  if (maxId >= tiles.tileCount())
    fail("{}: tile set has {} tiles, but dressing {} uses tile id {} ({} set needed)", tilesName, tiles.tileCount(),
         dressingName, maxId, tileSetName(dressing.tiling.tileSet));
  if (tiles.lightBands() > kMaxShadingBands || tiles.viewBands() > kMaxShadingBands)
    fail("{}: {} light / {} view SH bands; the renderer handles at most {}", tilesName, tiles.lightBands(),
         tiles.viewBands(), kMaxShadingBands);
}

Eigen::Matrix3d environmentRotation(const SceneLight& light) {
  return Eigen::AngleAxisd(light.rotationDeg * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

std::string lightName(const Scene& scene, int light) {
  return fmt::format("{}: lights[{}]", scene.file.empty() ? std::string("scene") : scene.file.string(), light);
}

int maxLightBands(const SceneData& data) {
  int bands = 1;
  for (const SceneObjectData& o : data.objects)
    for (const auto& t : o.tileSets) bands = std::max(bands, t->lightBands());
  return bands;
}

// a_v = A D(W_chart) c_e per render vertex of every object (scene_data.h).
void perVertexVectors(const SceneData& data, PreparedShEnvironment& env) {
  env.perVertex.resize(data.objects.size());
  env.perVertexBands.resize(data.objects.size());
  for (std::size_t o = 0; o < data.objects.size(); ++o) {
    const SceneObjectData& object = data.objects[o];
    const int bands = object.activeTiles().lightBands(), kl = bands * bands;
    env.perVertexBands[o] = bands;
    std::vector<float>& out = env.perVertex[o];
    out.assign(object.surface.vertices.size() * idx(kl) * 3, 0.0f);
    const int n = static_cast<int>(object.surface.vertices.size());
#pragma omp parallel for schedule(dynamic, 256)
    for (int v = 0; v < n; ++v) {
      std::array<double, 3 * kMaxShadingCoefficients> a{};
      shEnvironmentVector(env, vertexChartFrame(object.surface.vertices[idx(v)]), bands, a.data());
      for (int i = 0; i < kl; ++i)
        for (int ch = 0; ch < 3; ++ch)
          out[(idx(v) * idx(kl) + idx(i)) * 3 + idx(ch)] = static_cast<float>(a[idx(ch * kl + i)]);
    }
  }
}

}  // namespace

SceneData loadSceneData(const Scene& scene, bool quiet) {
  SceneData data;
  data.scene = scene;
  if (scene.objects.empty()) fail("{}: no objects", scene.file.string());
  std::size_t files = 0;
  for (const SceneObject& o : scene.objects) files += 1 + o.tileSets.size();
  for (const SceneLight& l : scene.lights) files += l.type == LightType::Environment ? 1 : 0;
  Progress progress("load scene", files, quiet);
  std::map<std::filesystem::path, std::shared_ptr<const TileLibrary>> loaded;
  for (const SceneObject& o : scene.objects) {
    SceneObjectData object;
    const std::string dressingName = o.dressing.string();
    if (!std::filesystem::exists(o.dressing)) fail("{}: no such dressing file", dressingName);
    object.dressing = loadDressing(o.dressing);
    object.surface = buildRenderSurface(object.dressing, o.tilesPerCell, dressingName);
    progress.advance();
    if (o.tileSets.empty()) fail("{}: object with dressing {} has no tile sets", scene.file.string(), dressingName);
    for (const std::filesystem::path& path : o.tileSets) {
      auto it = loaded.find(path);
      if (it == loaded.end()) {
        if (!std::filesystem::exists(path)) fail("{}: no such tile set file", path.string());
        it = loaded.emplace(path, std::make_shared<const TileLibrary>(loadBtfTiles(path))).first;
      }
      checkTilesFit(*it->second, object.dressing, path.string(), dressingName);
      object.tileSets.push_back(it->second);
      progress.advance();
    }
    if (o.activeTileSet < 0 || o.activeTileSet >= static_cast<int>(object.tileSets.size()))
      fail("{}: active tile set {} of {} out of range", scene.file.string(), o.activeTileSet, object.tileSets.size());
    object.activeTileSet = o.activeTileSet;
    object.firstTriangle = data.mesh.triangleCount();
    const int objectIndex = static_cast<int>(data.objects.size());
    TriangleMesh geometry;
    geometry.positions = object.dressing.mesh.positions;
    geometry.triangles = object.dressing.mesh.triangles;
    data.mesh.append(geometry);
    data.triangleObject.insert(data.triangleObject.end(), geometry.triangles.size(), objectIndex);
    data.objects.push_back(std::move(object));
  }
  data.environments.resize(scene.lights.size());
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const SceneLight& l = scene.lights[i];
    if (l.type != LightType::Environment) continue;
    if (l.builtinSky) {
      data.environments[i].emplace(proceduralSky());
    } else {
      if (!std::filesystem::exists(l.map)) fail("{}: no such environment map", l.map.string());
      data.environments[i].emplace(EnvironmentMap::load(l.map));
    }
    progress.advance();
  }
  progress.finish();
  return data;
}

int PreparedLights::shadowedLights() const {
  int n = 0;
  for (const PreparedLocalLight& l : local) n += l.shadows ? 1 : 0;
  for (const PreparedSampledEnvironment& e : sampledEnvironments) n += static_cast<int>(e.lights.size());
  return n;
}

PreparedLights prepareLights(const SceneData& data, const RenderPlan& plan, RenderStats& stats) {
  PreparedLights out;
  const Scene& scene = data.scene;
  for (const PlannedPass& pass : plan.passes) {
    Stopwatch clock;
    if (pass.kind == PassKind::Local) {
      for (int i : pass.lights) {
        const SceneLight& l = scene.lights[idx(i)];
        PreparedLocalLight p;
        p.sceneLight = i;
        p.point = l.type == LightType::Point;
        p.shadows = l.shadows;
        p.position = l.position;
        p.direction = l.direction.normalized();
        p.power = p.point ? l.intensity : l.irradiance;
        out.local.push_back(p);
      }
      stats.time(PassKind::Local) += clock.seconds();
    } else if (pass.kind == PassKind::ShProject) {
      for (int i : pass.lights) {
        const SceneLight& l = scene.lights[idx(i)];
        PreparedShEnvironment env;
        env.sceneLight = i;
        env.bands = l.shBands;
        env.rotation = l.shRotation;
        const EnvironmentSh sh = projectEnvironment(*data.environments[idx(i)], l.shBands);
        ++stats.shProjections;
        env.coefficients = sh.rotated(environmentRotation(l)).coefficients * l.scale;
        env.autocorrelation = hemisphericalAutocorrelation(std::max(l.shBands, maxLightBands(data)));
        out.shEnvironments.push_back(std::move(env));
      }
      stats.time(PassKind::ShProject) += clock.seconds();
    } else if (pass.kind == PassKind::ShEnvironment) {
      for (int i : pass.lights)
        for (PreparedShEnvironment& env : out.shEnvironments)
          if (env.sceneLight == i && env.rotation == ShRotationMode::PerVertex) perVertexVectors(data, env);
      stats.time(PassKind::ShEnvironment) += clock.seconds();
    } else if (pass.kind == PassKind::SampleLights) {
      for (int i : pass.lights) {
        const SceneLight& l = scene.lights[idx(i)];
        const EnvironmentMap& map = *data.environments[idx(i)];
        if (l.samples > map.pixelCount())
          fail("{}: {} samples, but the environment {} has only {} pixels", lightName(scene, i), l.samples,
               map.name(), map.pixelCount());
        PreparedSampledEnvironment env;
        env.sceneLight = i;
        env.lights = l.sampler == EnvSampler::Q2Tree ? q2TreeSample(map, l.samples).lights
                                                     : medianCut(map, l.samples).lights;
        const Eigen::Matrix3d r = environmentRotation(l);
        for (DirectionalLight& d : env.lights) {
          d.direction = (r * d.direction).normalized();
          d.irradiance *= l.scale;
        }
        stats.sampledLights += static_cast<int>(env.lights.size());
        out.sampledEnvironments.push_back(std::move(env));
      }
      stats.time(PassKind::SampleLights) += clock.seconds();
    }
  }
  return out;
}

void RenderStats::add(const RenderStats& other) {
  for (std::size_t k = 0; k < seconds.size(); ++k) seconds[k] += other.seconds[k];
  totalSeconds += other.totalSeconds;
  bvhBuilds += other.bvhBuilds;
  primaryBvhBuilds += other.primaryBvhBuilds;
  shProjections += other.shProjections;
  sampledLights += other.sampledLights;
  primaryRays += other.primaryRays;
  shadowRays += other.shadowRays;
  coveredPixels += other.coveredPixels;
  peakMemoryBytes = std::max(peakMemoryBytes, other.peakMemoryBytes);
}

std::string RenderStats::summary(const RenderPlan& plan) const {
  std::string out = "render times:\n";
  for (const PlannedPass& p : plan.passes) {
    bool first = true;  // a kind planned several times (per light) is reported once
    for (const PlannedPass& q : plan.passes) {
      if (&q == &p) break;
      if (q.kind == p.kind) first = false;
    }
    if (first) out += fmt::format("  {:<16} {:>8.3f} s\n", passKindName(p.kind), time(p.kind));
  }
  out += fmt::format("  {:<16} {:>8.3f} s\n", "total", totalSeconds);
  out += fmt::format(
      "counters: {} covered pixels, {} primary rays, {} shadow rays, {} sampled lights, {} SH projections, "
      "{} shadow BVH builds ({} for primary rays)\n",
      coveredPixels, primaryRays, shadowRays, sampledLights, shProjections, bvhBuilds, primaryBvhBuilds);
  if (peakMemoryBytes > 0) out += fmt::format("peak memory: {}\n", formatBytes(peakMemoryBytes));
  return out;
}

}  // namespace btf::engine
