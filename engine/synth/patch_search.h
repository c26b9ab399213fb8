#pragma once
// Candidate patch search for graph-cut texture synthesis (paper §3.2.2, after
// Kwatra et al. 2003, "Graphcut Textures", §3.1 "entire patch matching"): for
// every placement of a patch-sized window of the exemplar, the weighted SSD
// between the exemplar texels and the canvas texels that are already filled
// under the window. This brute-force CPU version is the reference a GPU kernel
// must reproduce.
#include "engine/synth/exemplar.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace btf::engine {

// A rectangle on the canvas, in texels; it must lie inside the canvas.
struct PatchWindow {
  int x = 0, y = 0;
  int width = 0, height = 0;
};

// Where candidate errors are measured: the full weighted coefficient space
// (rank 0, no copy of the exemplar) or a rank-r PCA space (projected copy of
// the exemplar, distances in the weighted metric truncated to r components).
class SearchSpace {
public:
  // `exemplar` must outlive the SearchSpace. rank ≤ 0 → full space; 1..dims →
  // PCA (rank = dims is an exact rotation, the same distances up to rounding).
  // Throws btf::Error for rank > dims.
  SearchSpace(const Exemplar& exemplar, int rank);

  const Exemplar& exemplar() const { return *exemplar_; }
  // 0 for the full space.
  int rank() const { return pca_ ? pca_->rank : 0; }
  // Length of a search-space vector.
  int dims() const { return pca_ ? pca_->rank : exemplar_->dims(); }
  const float* texel(int x, int y) const;
  // Per-dimension weights in this space (the exemplar's, or all 1 for PCA).
  const float* weights() const { return pca_ ? ones_.data() : exemplar_->weights().data(); }
  // Maps a full coefficient vector (exemplar dims) to dims() floats.
  void transform(const float* full, float* out) const;
  const PcaSpace* pca() const { return pca_ ? &*pca_ : nullptr; }

private:
  const Exemplar* exemplar_;
  std::optional<PcaSpace> pca_;
  std::vector<float> projected_;
  std::vector<float> ones_;
};

// A candidate: the exemplar texel that lands on the window's top-left texel.
struct Candidate {
  int x = 0, y = 0;
  double error = 0;  // weighted SSD summed over the overlap
};

// Errors of every candidate offset: (exemplar width − window width + 1) ×
// (exemplar height − window height + 1), row-major in the offset's y.
struct ErrorMap {
  int width = 0, height = 0;
  int overlap = 0;  // filled canvas texels under the window
  std::vector<double> error;
  double at(int x, int y) const { return error[static_cast<std::size_t>(y) * width + x]; }
};

struct PatchSearchResult {
  ErrorMap map;
  std::vector<Candidate> best;  // ascending error, ties by offset index (y·width + x)
};

// Precondition: the window lies inside the canvas and fits inside the
// exemplar; canvas dims equal the exemplar's. `keep` ≥ 1 best candidates are
// returned (fewer when the map is smaller). Deterministic for any thread count.
PatchSearchResult searchPatches(const SearchSpace& space, const Canvas& canvas, const PatchWindow& window, int keep);

// Kwatra-style randomised choice: uniform among every offset of the map whose
// error is within (1 + tolerance)·best + absoluteTolerance, chosen by `seed`.
// With no overlap every offset qualifies. Same inputs and seed, same result.
Candidate chooseCandidate(const PatchSearchResult& result, double tolerance, std::uint64_t seed,
                          double absoluteTolerance = 1e-9);

// SplitMix64 of seed and salt: the one seed-derivation of the synth module,
// so random streams are identical on every platform and standard library.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t salt);

}  // namespace btf::engine
