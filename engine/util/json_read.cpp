#include "engine/util/json_read.h"

#include "engine/util/error.h"

#include <algorithm>

namespace btf {
namespace {

struct DepthScan {
  int depth = 0;           // deepest nesting seen, capped at limit + 1
  std::size_t where = 0;   // offset of the bracket that went past the limit
};

DepthScan scanDepth(std::string_view text, bool allowComments, int limit) {
  DepthScan scan;
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        inString = false;
      }
      continue;
    }
    if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      ++depth;
      if (depth > scan.depth) scan.depth = depth;
      if (depth > limit) {
        scan.where = i;
        return scan;
      }
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);  // unbalanced brackets are the parser's to report
    } else if (allowComments && c == '/' && i + 1 < text.size()) {
      if (text[i + 1] == '/') {
        const std::size_t end = text.find('\n', i + 2);
        i = end == std::string_view::npos ? text.size() : end;
      } else if (text[i + 1] == '*') {
        const std::size_t end = text.find("*/", i + 2);
        i = end == std::string_view::npos ? text.size() : end + 1;
      }
    }
  }
  return scan;
}

// nlohmann's parse_error text is "[json.exception.parse_error.101] parse error
// at line 3, column 5: syntax error while parsing …"; keep what follows the
// position, since the position is restated in btftile's own form.
std::string parseErrorDetail(const char* what) {
  const std::string message = what;
  const std::size_t column = message.find("column ");
  if (column != std::string::npos) {
    const std::size_t colon = message.find(": ", column);
    if (colon != std::string::npos) return message.substr(colon + 2);
  }
  const std::size_t bracket = message.find("] ");
  return bracket == std::string::npos ? message : message.substr(bracket + 2);
}

}  // namespace

TextPosition textPosition(std::string_view text, std::size_t offset) {
  TextPosition position;
  offset = std::min(offset, text.size());
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      position.column = 1;
    } else {
      ++position.column;
    }
  }
  return position;
}

int jsonNestingDepth(std::string_view text, bool allowComments, int limit) {
  return scanDepth(text, allowComments, limit).depth;
}

nlohmann::json parseJson(std::string_view text, std::string_view source, const JsonReadOptions& options) {
  const DepthScan scan = scanDepth(text, options.allowComments, options.maxDepth);
  if (scan.depth > options.maxDepth) {
    const TextPosition at = textPosition(text, scan.where);
    fail("{}: JSON nested deeper than {} levels (line {}, column {})", source, options.maxDepth, at.line,
         at.column);
  }
  try {
    return nlohmann::json::parse(text.begin(), text.end(), nullptr, true, options.allowComments);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the character the parser stopped at.
    const TextPosition at = textPosition(text, e.byte == 0 ? 0 : e.byte - 1);
    fail("{}: line {}, column {}: {}", source, at.line, at.column, parseErrorDetail(e.what()));
  }
}

}  // namespace btf
