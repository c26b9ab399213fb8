#pragma once
// Pointer input of `btftile edit` (issue #7 part 4; paper §3.3, Fig. 7): the
// state machine that turns press / move / release events at window points
// into model actions, per tool:
//   Drag:       press on a feature in the exemplar, drag, release over a tile
//               side (→ Edge placement on that side's colour) or a tile
//               interior (→ Interior placement); elsewhere: nothing.
//   Flood:      a click in the exemplar segments a feature by flood fill from
//               that texel with the current threshold.
//   Foreground / Background: pressing and dragging in the exemplar adds
//               graph-cut seed texels (EditModel::segmentGraphCut cuts).
// The window's GLFW polling and the script's `press`/`move`/`release` lines
// both call these three functions, so scripted runs take the GUI's path.
// Errors of an action (a drop the constraints refuse, ...) become the model's
// status line and are counted; the document stays unchanged.
#include "apps/btftile/edit_layout.h"
#include "apps/btftile/edit_model.h"

#include <string>

namespace btf::app {

enum class EditTool { Drag, Flood, Foreground, Background };

// "drag", "flood", "fg", "bg"; btf::Error naming the choices otherwise.
EditTool parseEditTool(const std::string& text);
const char* editToolName(EditTool tool);

class EditInput {
public:
  explicit EditInput(EditModel& model) : model_(model) {}

  // Window pixels (edit_layout.h frame).
  void press(const EditLayout& layout, double x, double y);
  void move(const EditLayout& layout, double x, double y);
  void release(const EditLayout& layout, double x, double y);

  EditTool tool = EditTool::Drag;
  double threshold = 0.15;  // flood fill (segmentation.h relative colour distance)

  // The drag in progress, for drawing (EditScene).
  bool dragging() const { return dragged_ >= 0; }
  int draggedFeature() const { return dragged_; }
  double grabX() const { return grabX_; }
  double grabY() const { return grabY_; }
  double pointerX() const { return x_; }
  double pointerY() const { return y_; }
  const DropTarget& hover() const { return hover_; }
  // Actions that failed (their messages went to the model's status).
  int failures() const { return failures_; }
  const std::string& lastError() const { return lastError_; }

private:
  template <typename F>
  void attempt(F&& action);
  void seed(const EditLayout& layout, double x, double y);

  EditModel& model_;
  bool pressed_ = false;
  int dragged_ = -1;
  double grabX_ = 0, grabY_ = 0, x_ = 0, y_ = 0;
  DropTarget hover_;
  int failures_ = 0;
  std::string lastError_;
};

}  // namespace btf::app
