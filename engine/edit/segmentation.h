#pragma once
// User-guided feature extraction (paper §3.3, Fig. 7: the user marks features
// of the sample that tiling must keep whole). Two segmentations of an exemplar
// rendering (exemplar_view.h) and the small mask edits a user needs to clean
// the result up. Every FeatureMask returned here has a TIGHT box (the smallest
// one holding all its texels) inside the exemplar; an empty feature is the box
// 0×0 at (0, 0). Coordinates are exemplar texels, x right, y down.
#include "engine/edit/exemplar_view.h"
#include "engine/synth/feature_mask.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace btf::engine {

// The colour distance of flood fill: the linear-RGB Euclidean distance between
// `colour` and `seed`, relative to the seed's luminance,
//   d = ‖colour − seed‖₂ / max(Y(seed), floor),
// Y = Rec. 709 luminance (0.2126 R + 0.7152 G + 0.0722 B). `floor` (> 0) keeps
// a black seed from dividing by zero; flood fill passes 1% of the image's mean
// luminance (or 1e-6 for a black image). d = 0.1 reads "10% of the seed's
// brightness": the same threshold works for dark holes and bright plateaus.
double relativeColourDistance(const Eigen::Vector3f& colour, const Eigen::Vector3f& seed, double floor);

// The 4-connected region of texels reachable from (seedX, seedY) through
// texels whose relativeColourDistance to the SEED colour is ≤ threshold
// (≥ 0). threshold 0 keeps only texels of exactly the seed's colour. Throws
// btf::Error when the seed lies outside the image or threshold is negative or
// not finite.
FeatureMask floodFillFeature(const ExemplarImage& image, int seedX, int seedY, double threshold,
                             const std::string& name);

// Interactive graph-cut segmentation (Boykov & Jolly 2001, "Interactive graph
// cuts for optimal boundary & region segmentation", §2–3) by s-t min cut
// (Boykov–Kolmogorov max-flow, Boost.Graph):
//  - seeds ({x, y} texels) are hard constraints: foreground seeds are in the
//    feature, background seeds are not;
//  - data term of texel p for label L: −ln P(c_p | L), P a Gaussian kernel
//    density in linear RGB over the seed colours of L (at most 256 of them,
//    evenly strided), bandwidth h² = σ²/2 (σ² below), shifted per texel so
//    the smaller term is 0; kernels rather than one Gaussian, because a
//    background stroke crosses highlights and shadows;
//  - smoothness: each 4-neighbour pair (p, q) with different labels costs
//    smoothness · exp(−‖c_p − c_q‖² / (2σ²)), σ² the mean of ‖c_p − c_q‖²
//    over all 4-neighbour pairs (so the cost is contrast-relative and
//    scale-free). smoothness ≥ 0: 0 is a per-texel classifier, ~1–5 is typical.
// Throws btf::Error when either seed list is empty, a seed lies outside the
// image, a texel is seeded both ways, or smoothness is negative/not finite.
FeatureMask graphCutFeature(const ExemplarImage& image, std::span<const std::array<int, 2>> foregroundSeeds,
                            std::span<const std::array<int, 2>> backgroundSeeds, double smoothness,
                            const std::string& name);

// --- Mask edits. `exemplarWidth` × `exemplarHeight` is the exemplar's size;
// results stay inside it and keep the name. -----------------------------------

// Adds (add = true) or removes the disc of texels with (x − cx)² + (y − cy)²
// ≤ radius² (exemplar coordinates; radius ≥ 0, 0 = one texel). The centre may
// lie outside the exemplar (only the part inside is painted).
FeatureMask paintFeature(FeatureMask feature, int cx, int cy, int radius, bool add, int exemplarWidth,
                         int exemplarHeight);
// One step of 4-neighbour dilation (grows into the exemplar, not past it) /
// erosion (a texel stays if it and its 4 neighbours are in; texels on the
// exemplar border count outside neighbours as not in the feature).
FeatureMask dilateFeature(FeatureMask feature, int exemplarWidth, int exemplarHeight);
FeatureMask erodeFeature(FeatureMask feature);
// The largest 4-connected component (ties: the one whose first texel in raster
// order comes first). An empty feature stays empty.
FeatureMask largestComponent(FeatureMask feature);
// The 4-connected component holding exemplar texel (x, y); empty when (x, y)
// is not a feature texel. (Graph cut labels every region of the seeds'
// colour: this keeps the one the user clicked.)
FeatureMask componentAt(FeatureMask feature, int x, int y);
// Number of feature texels.
std::int64_t featureArea(const FeatureMask& feature);

// A feature from a full exemplar-sized 0/1 (or 0/non-zero) mask, row-major:
// the tight box of its non-zero texels.
FeatureMask featureFromFullMask(std::span<const std::uint8_t> full, int exemplarWidth, int exemplarHeight,
                                const std::string& name);
// The feature painted into a full exemplar-sized 0/1 mask. Throws btf::Error
// when the box does not fit into the exemplar or the mask size is not
// width × height.
std::vector<std::uint8_t> fullMask(const FeatureMask& feature, int exemplarWidth, int exemplarHeight);

// --- Files. A mask PNG is an 8-bit grey image of the WHOLE exemplar: 255 =
// feature, 0 = not (so it opens in any image editor, aligned with a rendering
// of the exemplar). -----------------------------------------------------------

// Written atomically. Throws btf::Error naming the file.
void saveFeatureMask(const std::filesystem::path& path, const FeatureMask& feature, int exemplarWidth,
                     int exemplarHeight);
// Any image OpenImageIO reads: a texel is in the feature when its first
// channel is ≥ half the full scale. The name is the file stem. When
// expectedWidth/expectedHeight are > 0 the image must have that size.
// Throws btf::Error naming the file (missing, truncated, wrong size).
FeatureMask loadFeatureMask(const std::filesystem::path& path, int expectedWidth = 0, int expectedHeight = 0);

}  // namespace btf::engine
