#pragma once
// What both renderers share (DESIGN.md "Rendering", paper §4.2): a scene with
// its files loaded (SceneData), the lights prepared for one frame
// (PreparedLights), the counters and measured times of a render (RenderStats)
// and its result (RenderResult). The CPU reference renderer (cpu_renderer.h)
// and the Vulkan renderer (compute/gpu_renderer.h) take the same SceneData and
// PreparedLights, so both shade from the same numbers.
//
// Frames and units: world space is the meshes' file units, right-handed, +Y up
// (scene.h). Radiance is linear RGB in the units of the lights (scene.h). An
// environment's "rotation_deg" turns the environment about +Y by that angle
// (counter-clockwise seen from +Y, the right-hand rule): the rotated
// environment is L'(ω) = scale · L(R_yᵀ ω). Every prepared quantity below has
// scale and rotation applied, so a renderer never looks at them again.
//
// Environment SH (the frequency-domain path): c_e = projectEnvironment of the
// map (bands = the light's sh_bands), then rotated by R_y and scaled. The
// per-pixel formula (btf_shading.h) is L_o = c(v)ᵀ A_{k_l×k_e} D(W) c_e with W
// the point's worldToTile matrix, D = shRotation, and A the top-left
// k_l × k_e block of hemisphericalAutocorrelation(max(light bands, env
// bands)): the exact hemispherical integral of the two expansions (equal to
// zero-padding c_e when k_e < k_l; no truncation of c_e when k_e > k_l).
//
// Per-vertex variant (sh_rotation "per-vertex"): per RenderVertex of every
// object, a_v = A D(W_chart) c_e (k_l × 3, W_chart rows = the vertex's
// orthonormalised tangent, bitangent, normal), with k_l the object's ACTIVE
// tile set's light bands. Per pixel: interpolate a over the triangle with the
// barycentrics, then a_tile = shRotationZQuarterTurns(k_l, −frameTurns) a (the
// chart → tile turn, exact), and L_o = c(v)ᵀ a_tile. A commutes with turns
// about the normal, so this equals the per-pixel result at the vertices.
#include "engine/light/directional_light.h"
#include "engine/light/environment_map.h"
#include "engine/render/effect_plan.h"
#include "engine/render/render_surface.h"
#include "engine/render/scene.h"
#include "engine/synth/btftiles_file.h"
#include "engine/tiling/dressing.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace btf::engine {

// One scene object with its files loaded.
struct SceneObjectData {
  Dressing dressing;
  RenderSurface surface;  // buildRenderSurface(dressing, tilesPerCell)
  // Every tile set of the object, in scene order (switching is instant: no
  // retiling, no resynthesis). Shared when several objects name one file.
  std::vector<std::shared_ptr<const TileLibrary>> tileSets;
  int activeTileSet = 0;
  int firstTriangle = 0;  // of this object in SceneData::mesh
  const TileLibrary& activeTiles() const { return *tileSets[static_cast<std::size_t>(activeTileSet)]; }
};

struct SceneData {
  Scene scene;
  std::vector<SceneObjectData> objects;
  // All objects concatenated (world = file units), for Embree: primary rays
  // of the CPU renderer and shadow rays of both. Triangle i belongs to
  // triangleObject[i] and is that object's triangle i − firstTriangle.
  TriangleMesh mesh;
  std::vector<int> triangleObject;
  // Per scene light: its loaded environment map (the .hdr/.exr or the
  // procedural sky), unscaled and unrotated; empty for point/directional.
  std::vector<std::optional<EnvironmentMap>> environments;

  // Object of a concatenated triangle and its index within the object.
  int objectOf(int triangle) const { return triangleObject[static_cast<std::size_t>(triangle)]; }
  int localTriangle(int triangle) const {
    return triangle - objects[static_cast<std::size_t>(objectOf(triangle))].firstTriangle;
  }
};

// Loads every dressing, tile set and environment of the scene. The dressing
// holds the mesh it was made from, so the scene's "mesh" is not re-read.
// Throws btf::Error naming the file: unreadable or invalid files, a tile set
// whose Wang colours differ from the dressing's or with fewer tiles than the
// dressing's largest tile id. Progress lines on stderr unless quiet.
SceneData loadSceneData(const Scene& scene, bool quiet);

// A point or directional light, world frame (scene.h units).
struct PreparedLocalLight {
  int sceneLight = -1;
  bool point = true;
  bool shadows = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // point
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // directional: unit, towards the light
  Eigen::Vector3d power = Eigen::Vector3d::Ones();      // I (point, W/sr) or E (directional, W/m²)
};

// An environment without shadows, frequency domain.
struct PreparedShEnvironment {
  int sceneLight = -1;
  int bands = 0;                 // k_e = bands²
  Eigen::MatrixX3d coefficients;  // c_e, k_e × 3, world, rotated and scaled
  ShRotationMode rotation = ShRotationMode::PerPixel;
  Eigen::MatrixXd autocorrelation;  // hemisphericalAutocorrelation(max(bands, max light bands of the scene's tile sets))
  // Per-vertex only: perVertex[object] holds vertices × k_l × 3 floats
  // (vertex-major, then SH index, then channel) with k_l = perVertexBands[object].
  std::vector<std::vector<float>> perVertex;
  std::vector<int> perVertexBands;
};

// An environment with shadows, importance-sampled into directional lights.
struct PreparedSampledEnvironment {
  int sceneLight = -1;
  std::vector<DirectionalLight> lights;  // world, rotated and scaled
};

struct PreparedLights {
  std::vector<PreparedLocalLight> local;
  std::vector<PreparedShEnvironment> shEnvironments;
  std::vector<PreparedSampledEnvironment> sampledEnvironments;
  int shadowedLights() const;  // shadowed local lights + Σ sampled lights
};

inline constexpr int kPassKinds = 9;  // PassKind values

struct RenderStats {
  std::array<double, kPassKinds> seconds{};  // measured wall clock per PassKind
  double totalSeconds = 0;
  // Counters (the planner tests check that unneeded work is not done).
  int bvhBuilds = 0;         // Embree scenes built for macroscale shadows (0 without shadowed lights)
  int primaryBvhBuilds = 0;  // Embree scenes for primary rays (CPU renderer only; shadows reuse it)
  int shProjections = 0;     // environment maps projected to SH
  int sampledLights = 0;     // directional lights made by q2tree / median cut
  std::uint64_t primaryRays = 0;
  std::uint64_t shadowRays = 0;
  std::uint64_t coveredPixels = 0;
  std::uint64_t peakMemoryBytes = 0;

  double& time(PassKind kind) { return seconds[static_cast<std::size_t>(kind)]; }
  double time(PassKind kind) const { return seconds[static_cast<std::size_t>(kind)]; }
  // Adds another run's times and counters (peak memory: the larger), e.g.
  // prepareLights' stats into a render's.
  void add(const RenderStats& other);
  // Several lines: seconds per pass of `plan` (in plan order), counters, memory.
  std::string summary(const RenderPlan& plan) const;
};

// Builds the lights for one frame, timing ShProject and SampleLights passes
// into stats (and counting shProjections and sampledLights). Only the lights
// the plan has passes for are prepared. Throws btf::Error for a sampler that
// fails (e.g. more samples than environment pixels), naming the light.
PreparedLights prepareLights(const SceneData& scene, const RenderPlan& plan, RenderStats& stats);

struct RenderResult {
  Image radiance;                     // linear RGB, width × height, row 0 = top
  std::vector<std::uint8_t> covered;  // per pixel (row-major), 1 where a surface was hit
  RenderStats stats;
};

}  // namespace btf::engine
