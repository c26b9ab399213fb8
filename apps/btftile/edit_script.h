#pragma once
// Scripted `btftile edit` (issue #7 part 5): a command file, one action per
// line, run through exactly the functions the mouse handlers and the panel
// call (EditInput for pointer events, EditModel for the rest), so a script
// under `xvfb-run` tests the GUI's path, and the docs' screenshots are made
// the same way. '#' starts a comment; blank lines are skipped. Coordinates:
// exemplar and tile texels as edit_layout.h (x right; exemplar y = its row,
// tile y up), window pixels for press/move/release.
//
//   light THETA PHI           light direction, degrees (θ from the normal)
//   view THETA PHI            view direction, degrees
//   tool drag|flood|fg|bg     the pointer tool (edit_input.h)
//   threshold T               flood-fill threshold of the flood tool
//   segment flood X Y T [NAME]   flood fill from exemplar texel (X, Y)
//   seed fg|bg X Y [X Y ...]  graph-cut seed texels
//   segment cut [NAME [SMOOTHNESS]]   graph cut of the seeds (smoothness 2)
//   clear-seeds
//   press X Y | move X Y | release X Y   pointer events at window pixels
//   drag NAME to tile T X Y   press on NAME's central mask texel, move, and
//                             release over texel (X, Y) of tile T: that texel
//                             then holds the central texel (a point within
//                             h/2 of a side drops onto the edge)
//   drag NAME to tile T X Y hold   the same without the release (the drag
//                             is drawn, e.g. for a screenshot) ...
//   drop                      ... released where the pointer is
//   select NAME | remove NAME
//   tune HUE SATURATION       colour tuning of the background (degrees, scale)
//   undo | redo | resynth
//   save [TILES [CONSTRAINTS]]   to the given paths or the command line's
//   frames N                  present N frames
//   screenshot NAME           present a frame, write DIR/NAME.png (--screenshots)
//   expect-placements N       fail unless the document has N placements
//   expect-failures N         fail unless N pointer actions failed so far
//   status                    print the status line (e.g. the last re-synthesis report)
//   quit                      stop the script and close the window
#include "apps/btftile/edit_input.h"
#include "apps/btftile/edit_layout.h"
#include "apps/btftile/edit_model.h"

#include <filesystem>
#include <string>
#include <vector>

namespace btf::app {

struct EditScriptLine {
  int number = 0;                  // 1-based line in the file
  std::vector<std::string> words;  // whitespace-separated, comment removed
};

// Splits `text` into lines of words ('#' comments and blank lines dropped).
std::vector<EditScriptLine> parseEditScript(const std::string& text);
std::vector<EditScriptLine> loadEditScript(const std::filesystem::path& path);  // btf::Error naming the file

// What a script drives: the window (EditApp) or a test double.
class EditScriptTarget {
public:
  virtual ~EditScriptTarget() = default;
  virtual EditModel& model() = 0;
  virtual EditInput& input() = 0;
  virtual const EditLayout& layout() const = 0;
  virtual void present(int frames) = 0;                 // draw and show `frames` frames
  virtual void screenshot(const std::string& name) = 0;  // present one, write it
  virtual void close() = 0;
};

// Runs one line. Returns false after `quit`. Throws btf::Error naming
// `where`, the line number and the problem (unknown command, bad number,
// unknown feature, a failed action or expectation).
bool runEditScriptLine(EditScriptTarget& target, const EditScriptLine& line, const std::string& where);
// Runs every line, presenting one frame after each. Returns false after `quit`.
bool runEditScript(EditScriptTarget& target, const std::vector<EditScriptLine>& lines, const std::string& where);

// The window points of `drag NAME to tile T X Y`: the press on the feature's
// central mask texel (the one nearest its box centre) and the release over
// tile texel (x, y). Throws btf::Error for an unknown feature or tile.
struct DragGesture {
  double fromX = 0, fromY = 0, toX = 0, toY = 0;
};
DragGesture featureToTileGesture(const EditModel& model, const EditLayout& layout, int feature, int tile, int x,
                                 int y);

}  // namespace btf::app
