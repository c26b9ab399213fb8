// Limits and push-constant layouts shared by the C++ host code and the GLSL
// shaders: this file is valid C++ and GLSL, so the two sides cannot disagree.
// Keep every struct a sequence of 4-byte scalars (uint, int, float) padded to
// 16 bytes: then std430/push-constant layout and C++ layout are identical,
// which the static_asserts at the end check on the C++ side.
#ifndef BTFTILE_SHADERS_SHARED_LAYOUT_H
#define BTFTILE_SHADERS_SHARED_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
namespace btf::shaders {
using uint = std::uint32_t;
#endif

// ---- SH fit (shaders/sh_fit_project.comp.glsl, sh_fit_solve.comp.glsl) ----
// The GPU fitter handles up to 8 bands (k = 64 coefficients), the limit of
// shaders/sh_basis.glsl; the CPU fitter goes to 16.
#define BTF_SH_FIT_MAX_BANDS 8
#define BTF_SH_FIT_MAX_COEFFS 64
// Projection GEMM tile: a workgroup of LOCAL_X × LOCAL_Y invocations computes
// MAX_COEFFS rows × TILE_COLUMNS columns of B' = P·F, each invocation a 4×4
// block, stepping through the M samples TILE_DEPTH at a time. So a dispatch
// has columns / 4 threads in x and LOCAL_Y threads in y.
#define BTF_SH_FIT_PROJECT_LOCAL_X 16
#define BTF_SH_FIT_PROJECT_LOCAL_Y 16
#define BTF_SH_FIT_COLUMNS_PER_THREAD 4
#define BTF_SH_FIT_ROWS_PER_THREAD 4
#define BTF_SH_FIT_TILE_COLUMNS 64
#define BTF_SH_FIT_TILE_DEPTH 16
// λ search and back-rotation: one invocation per column.
#define BTF_SH_FIT_SOLVE_LOCAL_X 64

struct ShFitProjectConstants {
  uint coefficients;  // k, rows of the projection (<= BTF_SH_FIT_MAX_COEFFS)
  uint samples;       // M, rows of the sample matrix
  uint columns;       // n, functions in this dispatch
  uint pad0;
};

struct ShFitSolveConstants {
  uint coefficients;  // k
  uint columns;       // n
  uint leastSquares;  // 1: λ = 0 for every column (FitMode::LeastSquares)
  uint pad0;
};

// ---- SH basis test kernel (shaders/sh_eval_test.comp.glsl) ----
#define BTF_SH_EVAL_LOCAL_X 64

struct ShEvalTestConstants {
  uint bands;  // 1..8
  uint count;  // directions
  uint pad0;
  uint pad1;
};

#ifdef __cplusplus
static_assert(sizeof(ShFitProjectConstants) == 16 && alignof(ShFitProjectConstants) == 4);
static_assert(sizeof(ShFitSolveConstants) == 16 && alignof(ShFitSolveConstants) == 4);
static_assert(sizeof(ShEvalTestConstants) == 16 && alignof(ShEvalTestConstants) == 4);
static_assert(BTF_SH_FIT_MAX_COEFFS == BTF_SH_FIT_MAX_BANDS * BTF_SH_FIT_MAX_BANDS);
static_assert(BTF_SH_FIT_TILE_COLUMNS == BTF_SH_FIT_PROJECT_LOCAL_X * BTF_SH_FIT_COLUMNS_PER_THREAD);
static_assert(BTF_SH_FIT_MAX_COEFFS == BTF_SH_FIT_PROJECT_LOCAL_Y * BTF_SH_FIT_ROWS_PER_THREAD);
// Each invocation loads an equal share of both shared-memory tiles.
static_assert((BTF_SH_FIT_TILE_DEPTH * BTF_SH_FIT_TILE_COLUMNS) % (BTF_SH_FIT_PROJECT_LOCAL_X * BTF_SH_FIT_PROJECT_LOCAL_Y) == 0);
static_assert((BTF_SH_FIT_TILE_DEPTH * BTF_SH_FIT_MAX_COEFFS) % (BTF_SH_FIT_PROJECT_LOCAL_X * BTF_SH_FIT_PROJECT_LOCAL_Y) == 0);
// The energy of a tile's columns is summed by the first TILE_COLUMNS invocations.
static_assert(BTF_SH_FIT_TILE_COLUMNS <= BTF_SH_FIT_PROJECT_LOCAL_X * BTF_SH_FIT_PROJECT_LOCAL_Y);
// Shared memory within Vulkan's guaranteed 16 KiB.
static_assert(BTF_SH_FIT_TILE_DEPTH * (BTF_SH_FIT_TILE_COLUMNS + BTF_SH_FIT_MAX_COEFFS) * 4 <= 16384);
static_assert(BTF_SH_FIT_MAX_COEFFS * BTF_SH_FIT_SOLVE_LOCAL_X * 4 <= 16384);
}  // namespace btf::shaders
#endif

#endif  // BTFTILE_SHADERS_SHARED_LAYOUT_H
