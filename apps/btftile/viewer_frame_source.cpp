// The frame source of `btftile view` (issue #5 part 8). See
// viewer_frame_source.h; this file is the one to change when the renderer
// behind the viewer changes.
#include "apps/btftile/viewer_frame_source.h"

#include "compute/gpu_renderer.h"
#include "engine/render/cpu_renderer.h"
#include "engine/render/dress_preview.h"
#include "engine/render/tone_map.h"
#include "engine/util/error.h"
#include "engine/util/srgb.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace btf::app {

FrameSourceKind parseFrameSourceKind(const std::string& text) {
  if (text == "gpu") return FrameSourceKind::Gpu;
  if (text == "cpu") return FrameSourceKind::Cpu;
  if (text == "preview") return FrameSourceKind::Preview;
  fail("renderer '{}' is unknown (gpu, cpu, preview)", text);
}

FrameSource::FrameSource(compute::Context& context, const engine::SceneData& data, FrameSourceKind kind)
    : data_(data), kind_(kind) {
  if (data.objects.empty()) fail("viewer: the scene has no objects");
  switch (kind) {
    case FrameSourceKind::Gpu:
      name_ = "Vulkan raster renderer";
      gpu_ = std::make_unique<compute::GpuRenderer>(context, data);
      break;
    case FrameSourceKind::Cpu: name_ = "CPU reference renderer"; break;
    case FrameSourceKind::Preview: name_ = "dressing preview"; break;
  }
}

FrameSource::~FrameSource() = default;

engine::Image FrameSource::render(const FrameInputs& in) {
  if (&in.data != &data_) fail("viewer: the frame source was made for another scene");
  if (kind_ == FrameSourceKind::Gpu) {
    for (std::size_t o = 0; o < data_.objects.size(); ++o) {
      const int object = static_cast<int>(o);
      if (gpu_->activeTileSet(object) != data_.objects[o].activeTileSet)
        gpu_->setActiveTileSet(object, data_.objects[o].activeTileSet);
    }
    engine::RenderResult result = gpu_->render(in.camera, in.plan, in.lights);
    stats_ = result.stats;
    return std::move(result.radiance);
  }
  if (kind_ == FrameSourceKind::Cpu) {
    engine::RenderResult result = engine::renderCpu(data_, in.plan, in.lights, in.camera, {});
    stats_ = result.stats;
    return std::move(result.radiance);
  }
  // The preview frames the first object itself; only the view axis and the
  // field of view follow the camera.
  engine::PreviewOptions options;
  options.width = in.camera.width;
  options.height = in.camera.height;
  options.samplesPerAxis = 1;
  options.viewDirection = -in.camera.forward;
  options.fovDegrees = 2.0 * std::atan(in.camera.tanHalfFov) * 180.0 / std::numbers::pi;
  return engine::renderDressingPreview(data_.objects.front().dressing, options);
}

void encodeDisplayImage(const engine::Image& radiance, const engine::SceneOutput& output, bool bgra,
                        std::uint8_t* out) {
  // The formulas of `btftile render`'s PNGs (tone_map.h), so a screenshot
  // without the overlay matches the offline image code for code.
  const engine::Srgb8Encoder& encode = engine::Srgb8Encoder::instance();
  const auto scale = static_cast<float>(std::exp2(output.exposure));
  const std::size_t pixels = static_cast<std::size_t>(radiance.width) * radiance.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* rgb = radiance.rgb.data() + 3 * p;
    std::uint8_t code[3];
    for (int c = 0; c < 3; ++c) code[c] = encode(engine::toneMapValue(rgb[c], output.toneMap, scale));
    std::uint8_t* px = out + 4 * p;
    px[0] = bgra ? code[2] : code[0];
    px[1] = code[1];
    px[2] = bgra ? code[0] : code[2];
    px[3] = 255;
  }
}

}  // namespace btf::app
