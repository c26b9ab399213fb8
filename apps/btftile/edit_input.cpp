// Pointer input of `btftile edit`: press / move / release → model actions per
// tool (issue #7 part 4; paper §3.3, Fig. 7). See edit_input.h.
#include "apps/btftile/edit_input.h"

#include "engine/util/error.h"

#include <cmath>

namespace btf::app {

EditTool parseEditTool(const std::string& text) {
  if (text == "drag") return EditTool::Drag;
  if (text == "flood") return EditTool::Flood;
  if (text == "fg") return EditTool::Foreground;
  if (text == "bg") return EditTool::Background;
  fail("edit: tool '{}' is not drag, flood, fg or bg", text);
}

const char* editToolName(EditTool tool) {
  switch (tool) {
    case EditTool::Drag: return "drag";
    case EditTool::Flood: return "flood";
    case EditTool::Foreground: return "fg";
    default: return "bg";
  }
}

template <typename F>
void EditInput::attempt(F&& action) {
  try {
    action();
  } catch (const Error& e) {
    ++failures_;
    lastError_ = e.what();
    model_.setStatus(lastError_);
  }
}

void EditInput::seed(const EditLayout& layout, double x, double y) {
  double ex = 0, ey = 0;
  if (!layout.exemplarPoint(x, y, ex, ey)) return;
  model_.addSeed(tool == EditTool::Foreground, static_cast<int>(ex), static_cast<int>(ey));
}

void EditInput::press(const EditLayout& layout, double x, double y) {
  pressed_ = true;
  x_ = x;
  y_ = y;
  double ex = 0, ey = 0;
  const bool inExemplar = layout.exemplarPoint(x, y, ex, ey);
  switch (tool) {
    case EditTool::Drag: {
      if (!inExemplar) return;
      const int feature = model_.featureAt(static_cast<int>(ex), static_cast<int>(ey));
      model_.select(feature);
      if (feature < 0) return;
      const engine::FeatureMask& f = model_.document().constraints().features[static_cast<std::size_t>(feature)];
      dragged_ = feature;
      grabX_ = ex - f.x;
      grabY_ = ey - f.y;
      hover_ = {};
      return;
    }
    case EditTool::Flood:
      if (inExemplar)
        attempt([&] { model_.segmentFlood(static_cast<int>(ex), static_cast<int>(ey), threshold, ""); });
      return;
    default: seed(layout, x, y); return;
  }
}

void EditInput::move(const EditLayout& layout, double x, double y) {
  x_ = x;
  y_ = y;
  if (!pressed_) return;
  if (dragged_ >= 0) hover_ = layout.dropTarget(x, y);
  if (tool == EditTool::Foreground || tool == EditTool::Background) seed(layout, x, y);
}

void EditInput::release(const EditLayout& layout, double x, double y) {
  move(layout, x, y);
  pressed_ = false;
  const int feature = dragged_;
  dragged_ = -1;
  if (feature < 0) return;
  const DropTarget target = layout.dropTarget(x, y);
  hover_ = {};
  if (target.kind == DropTarget::Kind::None) return;  // dropped off the tiles: nothing happens
  attempt([&] { model_.place(model_.placementFor(feature, target, grabX_, grabY_)); });
}

}  // namespace btf::app
