#pragma once
// Display of a rendered radiance image (DESIGN.md "Rendering"): exposure,
// a tone-map operator, sRGB 8-bit PNG; or linear EXR. The same per-channel
// formulas run in the viewer's shader (mirror them exactly):
//
//   x = radiance · 2^exposure                         (exposure in stops)
//   reinhard:  y = x / (1 + x)
//   aces:      y = clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)
//              (Narkowicz's fit of the ACES filmic curve)
//   clamp:     y = clamp(x, 0, 1)
//   8-bit:     code = encodeSrgb8(y)  (engine/util/srgb.h, exact sRGB curve)
//
// Negative or NaN radiance maps to 0. EXR output is the linear radiance as
// rendered: neither exposure nor operator (scene.h).
#include "engine/image/image.h"
#include "engine/render/scene.h"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace btf::engine {

// y for one channel value (formulas above), in [0, 1].
float toneMapValue(float x, ToneMap op, float exposureScale);

// The tone-mapped image, display-referred linear values in [0, 1].
Image toneMapImage(const Image& radiance, ToneMap op, double exposureStops);

// sRGB 8-bit codes, 3 per pixel, row-major.
std::vector<std::uint8_t> toneMapSrgb8(const Image& radiance, ToneMap op, double exposureStops);

// Writes .png (tone-mapped, sRGB 8-bit) or .exr (linear), atomically; the
// format is the extension's. Throws btf::Error naming the file for another
// extension or a failed write.
void writeRender(const std::filesystem::path& path, const Image& radiance, const SceneOutput& output);
// The extension check of writeRender alone (so a caller fails before rendering).
void checkRenderOutput(const std::filesystem::path& path);

}  // namespace btf::engine
