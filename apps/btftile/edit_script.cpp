// Scripted `btftile edit`: the command-file parser and runner (issue #7 part
// 5). See edit_script.h for the commands.
#include "apps/btftile/edit_script.h"

#include "engine/util/error.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace btf::app {
namespace {

// Errors of one line: "script S.txt line 4 (drag ...): the problem".
struct LineContext {
  const EditScriptLine& line;
  const std::string& where;

  template <typename... Args>
  [[noreturn]] void error(fmt::format_string<Args...> format, Args&&... args) const {
    fail("{} line {} ({}): {}", where, line.number, fmt::join(line.words, " "),
         fmt::format(format, std::forward<Args>(args)...));
  }
  void expectWords(std::size_t lo, std::size_t hi) const {
    const std::size_t n = line.words.size() - 1;
    if (n < lo || n > hi) {
      if (lo == hi) error("takes {} arguments, got {}", lo, n);
      error("takes {} to {} arguments, got {}", lo, hi, n);
    }
  }
  double number(std::size_t i) const {
    const std::string& w = line.words.at(i);
    double value = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
    if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(value))
      error("'{}' is not a number", w);
    return value;
  }
  int integer(std::size_t i) const {
    const double v = number(i);
    if (v != std::floor(v) || std::abs(v) > std::numeric_limits<int>::max()) error("'{}' is not an integer", line.words[i]);
    return static_cast<int>(v);
  }
  int feature(const EditModel& model, std::size_t i) const {
    const int f = model.document().findFeature(line.words.at(i));
    if (f < 0) error("no feature called '{}'", line.words[i]);
    return f;
  }
};

}  // namespace

std::vector<EditScriptLine> parseEditScript(const std::string& text) {
  std::vector<EditScriptLine> lines;
  std::istringstream in(text);
  std::string raw;
  for (int number = 1; std::getline(in, raw); ++number) {
    if (const std::size_t hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    std::istringstream words(raw);
    EditScriptLine line{number, {}};
    for (std::string w; words >> w;) line.words.push_back(w);
    if (!line.words.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

std::vector<EditScriptLine> loadEditScript(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open the edit script", path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parseEditScript(text.str());
}

DragGesture featureToTileGesture(const EditModel& model, const EditLayout& layout, int feature, int tile, int x,
                                 int y) {
  const auto& features = model.document().constraints().features;
  if (feature < 0 || feature >= static_cast<int>(features.size())) fail("edit: no feature {}", feature);
  const engine::FeatureMask& f = features[static_cast<std::size_t>(feature)];
  int bestX = -1, bestY = -1;
  double best = std::numeric_limits<double>::max();
  for (int by = 0; by < f.height; ++by)
    for (int bx = 0; bx < f.width; ++bx) {
      const double d = std::hypot(bx + 0.5 - f.width / 2.0, by + 0.5 - f.height / 2.0);
      if (f.contains(bx, by) && d < best) {
        best = d;
        bestX = bx;
        bestY = by;
      }
    }
  if (bestX < 0) fail("edit: feature {} has no texels to grab", f.name);
  const auto from = layout.exemplarToWindow(f.x + bestX + 0.5, f.y + bestY + 0.5);
  const auto to = layout.tileToWindow(tile, x + 0.5, y + 0.5);
  return {from[0], from[1], to[0], to[1]};
}

bool runEditScriptLine(EditScriptTarget& target, const EditScriptLine& line, const std::string& where) {
  const LineContext c{line, where};
  const std::string& command = line.words.at(0);
  EditModel& model = target.model();
  EditInput& input = target.input();
  try {
    if (command == "light" || command == "view") {
      c.expectWords(2, 2);
      if (command == "light")
        model.setLight(c.number(1), c.number(2));
      else
        model.setView(c.number(1), c.number(2));
    } else if (command == "tool") {
      c.expectWords(1, 1);
      input.tool = parseEditTool(line.words[1]);
    } else if (command == "threshold") {
      c.expectWords(1, 1);
      input.threshold = c.number(1);
    } else if (command == "segment") {
      if (line.words.size() < 2) c.error("needs 'flood' or 'cut'");
      if (line.words[1] == "flood") {
        c.expectWords(4, 5);
        model.segmentFlood(c.integer(2), c.integer(3), c.number(4), line.words.size() > 5 ? line.words[5] : "");
      } else if (line.words[1] == "cut") {
        c.expectWords(1, 3);
        model.segmentGraphCut(line.words.size() > 3 ? c.number(3) : 2.0, line.words.size() > 2 ? line.words[2] : "");
      } else {
        c.error("'{}' is not flood or cut", line.words[1]);
      }
    } else if (command == "seed") {
      if (line.words.size() < 4 || line.words.size() % 2 != 0) c.error("needs fg|bg and pairs of X Y");
      const bool fg = line.words[1] == "fg";
      if (!fg && line.words[1] != "bg") c.error("'{}' is not fg or bg", line.words[1]);
      for (std::size_t i = 2; i + 1 < line.words.size(); i += 2) model.addSeed(fg, c.integer(i), c.integer(i + 1));
    } else if (command == "clear-seeds") {
      c.expectWords(0, 0);
      model.clearSeeds();
    } else if (command == "press" || command == "move" || command == "release") {
      c.expectWords(2, 2);
      const double x = c.number(1), y = c.number(2);
      if (command == "press") input.press(target.layout(), x, y);
      if (command == "move") input.move(target.layout(), x, y);
      if (command == "release") input.release(target.layout(), x, y);
    } else if (command == "drag") {
      c.expectWords(6, 7);
      const bool hold = line.words.size() == 8;
      if (hold && line.words[7] != "hold") c.error("'{}' is not 'hold'", line.words[7]);
      if (line.words[2] != "to" || line.words[3] != "tile") c.error("expected 'drag NAME to tile T X Y'");
      const int tile = c.integer(4);
      if (tile < 0 || tile >= target.layout().tileCount()) c.error("tile {} is outside 0..{}", tile, target.layout().tileCount() - 1);
      const DragGesture g = featureToTileGesture(model, target.layout(), c.feature(model, 1), tile, c.integer(5),
                                                 c.integer(6));
      input.tool = EditTool::Drag;
      input.press(target.layout(), g.fromX, g.fromY);
      constexpr int kSteps = 4;  // a few moves in between, drawn like a real drag
      for (int i = 1; i <= kSteps; ++i) {
        const double a = static_cast<double>(i) / kSteps;
        input.move(target.layout(), g.fromX + a * (g.toX - g.fromX), g.fromY + a * (g.toY - g.fromY));
        target.present(1);
      }
      if (!hold) input.release(target.layout(), g.toX, g.toY);
    } else if (command == "drop") {
      c.expectWords(0, 0);
      if (!input.dragging()) c.error("no drag is held");
      input.release(target.layout(), input.pointerX(), input.pointerY());
    } else if (command == "select") {
      c.expectWords(1, 1);
      model.select(c.feature(model, 1));
    } else if (command == "remove") {
      c.expectWords(1, 1);
      model.removeFeature(c.feature(model, 1));
    } else if (command == "tune") {
      c.expectWords(2, 2);
      engine::ColourTuning tuning = model.document().tuning();
      tuning.hueDegrees = c.number(1);
      tuning.saturation = c.number(2);
      model.tune(tuning);
    } else if (command == "undo") {
      c.expectWords(0, 0);
      model.undo();
    } else if (command == "redo") {
      c.expectWords(0, 0);
      model.redo();
    } else if (command == "resynth") {
      c.expectWords(0, 0);
      model.resynthesize();
    } else if (command == "save") {
      c.expectWords(0, 2);
      model.save(line.words.size() > 1 ? line.words[1] : "", line.words.size() > 2 ? line.words[2] : "");
    } else if (command == "frames") {
      c.expectWords(1, 1);
      target.present(c.integer(1));
    } else if (command == "screenshot") {
      c.expectWords(1, 1);
      target.screenshot(line.words[1]);
    } else if (command == "expect-placements") {
      c.expectWords(1, 1);
      const auto n = model.document().constraints().placements.size();
      if (static_cast<int>(n) != c.integer(1)) c.error("the document has {} placements", n);
    } else if (command == "expect-failures") {
      c.expectWords(1, 1);
      if (input.failures() != c.integer(1))
        c.error("{} pointer actions failed (last: {})", input.failures(), input.lastError());
    } else if (command == "status") {
      c.expectWords(0, 0);
      fmt::print("{} line {}: {}\n", where, line.number, model.status());
    } else if (command == "quit") {
      c.expectWords(0, 0);
      target.close();
      return false;
    } else {
      c.error("unknown command '{}'", command);
    }
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(where, 0) == 0) throw;  // already names the line
    c.error("{}", what);
  }
  return true;
}

bool runEditScript(EditScriptTarget& target, const std::vector<EditScriptLine>& lines, const std::string& where) {
  for (const EditScriptLine& line : lines) {
    if (!runEditScriptLine(target, line, where)) return false;
    target.present(1);
  }
  return true;
}

}  // namespace btf::app
