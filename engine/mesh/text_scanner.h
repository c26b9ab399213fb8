#pragma once
// Line-by-line tokenizer shared by the text mesh readers (OBJ, PLY ascii, OFF).
// Internal to engine/mesh. It never allocates per token and reports errors as
// "<name>:<line>: <problem>" so a user can open the file at that line.
#include "engine/util/error.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

namespace btf::engine::detail {

class TextScanner {
public:
  TextScanner(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  // Advances to the next line; false at the end of the text. Strips '\r' and,
  // if commentChar != 0, everything from that character on.
  bool nextLine(char commentChar) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line_ = text_.substr(pos_, stop - pos_);
    pos_ = stop == text_.size() ? stop : stop + 1;
    ++lineNumber_;
    if (commentChar != 0) {
      const std::size_t hash = line_.find(commentChar);
      if (hash != std::string_view::npos) line_ = line_.substr(0, hash);
    }
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    cursor_ = 0;
    return true;
  }

  // Next whitespace-separated token of the current line; empty at its end.
  std::string_view token() {
    while (cursor_ < line_.size() && isSpace(line_[cursor_])) ++cursor_;
    const std::size_t begin = cursor_;
    while (cursor_ < line_.size() && !isSpace(line_[cursor_])) ++cursor_;
    return line_.substr(begin, cursor_ - begin);
  }
  bool atLineEnd() {
    while (cursor_ < line_.size() && isSpace(line_[cursor_])) ++cursor_;
    return cursor_ >= line_.size();
  }

  // Reads the next token as a finite double; `what` names it in errors.
  double finiteDouble(const char* what) {
    const std::string_view tok = token();
    if (tok.empty()) error("missing {}", what);
    const double value = parseDouble(tok, what);
    if (!std::isfinite(value)) error("{} is not finite ('{}')", what, tok);
    return value;
  }
  double parseDouble(std::string_view tok, const char* what) const {
    double value = 0.0;
    const char* first = tok.data();
    if (!tok.empty() && tok.front() == '+') ++first;  // from_chars rejects a leading '+'
    const auto [ptr, ec] = std::from_chars(first, tok.data() + tok.size(), value);
    // Overflow ("1e999") is an infinite coordinate, reported as such by the caller.
    if (ec == std::errc::result_out_of_range) return tok.front() == '-' ? -INFINITY : INFINITY;
    if (ec != std::errc() || ptr != tok.data() + tok.size()) error("{} '{}' is not a number", what, tok);
    return value;
  }
  long long integer(const char* what) {
    const std::string_view tok = token();
    if (tok.empty()) error("missing {}", what);
    return parseInteger(tok, what);
  }
  long long parseInteger(std::string_view tok, const char* what) const {
    long long value = 0;
    const char* first = tok.data();
    if (!tok.empty() && tok.front() == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, tok.data() + tok.size(), value);
    if (ec != std::errc() || ptr != tok.data() + tok.size()) error("{} '{}' is not an integer", what, tok);
    return value;
  }

  template <typename... Args>
  [[noreturn]] void error(fmt::format_string<Args...> format, Args&&... args) const {
    fail("{}:{}: {}", name_, lineNumber_, fmt::format(format, std::forward<Args>(args)...));
  }

  std::string_view line() const { return line_; }
  int lineNumber() const { return lineNumber_; }
  // Byte offset just past the current line (for PLY: where binary data starts).
  std::size_t offset() const { return pos_; }
  const std::string& name() const { return name_; }

private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v' || c == '\r'; }

  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::size_t cursor_ = 0;
  int lineNumber_ = 0;
};

}  // namespace btf::engine::detail
