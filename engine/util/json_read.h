#pragma once
// Reading JSON that comes from outside btftile (file headers, scenes, job
// files, constraints) within limits. The nesting depth is checked on the raw
// text before parsing, because nlohmann's values are copied, printed and
// destroyed recursively: a document nested 10^5 deep would overflow the stack
// long after the parser accepted it. Syntax errors name the source, the line
// and the column, so a hand-edited file can be fixed from the message alone.
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace btf {

struct JsonReadOptions {
  int maxDepth = 64;           // objects and arrays inside each other; every btftile format needs < 10
  bool allowComments = false;  // // and /* */ comments (JSONC), for files people write by hand
};

// Parses `text`; `source` names it in errors ("scene.json", "file X: header").
// Throws btf::Error on a syntax error ("SOURCE: line L, column C: …") or when
// the nesting is deeper than options.maxDepth.
nlohmann::json parseJson(std::string_view text, std::string_view source, const JsonReadOptions& options = {});

// The deepest nesting of objects and arrays in `text` (0 for a scalar), not
// counting brackets inside strings (or comments, when allowed); stops early
// once it exceeds `limit` and returns that depth. Linear in the text, no
// recursion.
int jsonNestingDepth(std::string_view text, bool allowComments, int limit);

// Line and column (both 1-based) of byte `offset` of `text`.
struct TextPosition {
  int line = 1;
  int column = 1;
};
TextPosition textPosition(std::string_view text, std::size_t offset);

}  // namespace btf
