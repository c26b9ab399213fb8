#include "engine/util/error.h"
#include "engine/util/json_read.h"

#include <gtest/gtest.h>

#include <string>

namespace btf {
namespace {

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string errorOf(const std::string& text, const JsonReadOptions& options = {}) {
  try {
    parseJson(text, "t.json", options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonRead, DepthCountsBracketsOutsideStringsOnly) {
  EXPECT_EQ(jsonNestingDepth("3", false, 64), 0);
  EXPECT_EQ(jsonNestingDepth(R"({"a": [1, {"b": "[[[[\"[["}]})", false, 64), 3);
  EXPECT_EQ(jsonNestingDepth("[1, // [[[[\n 2]", true, 64), 1);
  EXPECT_EQ(jsonNestingDepth("[1, /* {{{ */ 2]", true, 64), 1);
  EXPECT_EQ(jsonNestingDepth(nested(1000000), false, 64), 65);  // stops past the limit
}

TEST(JsonRead, DeepDocumentsAreRefusedBeforeParsing) {
  EXPECT_NO_THROW(parseJson(nested(64), "t.json"));
  const std::string message = errorOf(nested(1000000));
  EXPECT_NE(message.find("t.json: JSON nested deeper than 64 levels (line 1, column 65)"), std::string::npos)
      << message;
}

TEST(JsonRead, SyntaxErrorsNameLineAndColumn) {
  //   line 1: {
  //   line 2:   "a": 1,
  //   line 3: }          <- a trailing comma: the parser stops at the '}' in column 1
  const std::string message = errorOf("{\n  \"a\": 1,\n}");
  EXPECT_EQ(message.rfind("t.json: line 3, column 1: ", 0), 0u) << message;
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
}

TEST(JsonRead, CommentsOnlyWhenAllowed) {
  const std::string text = "{\n  // the answer\n  \"a\": /* forty-two */ 42\n}";
  EXPECT_NE(errorOf(text).find("line 2, column 3"), std::string::npos) << errorOf(text);
  const nlohmann::json value = parseJson(text, "t.json", {.allowComments = true});
  EXPECT_EQ(value.at("a").get<int>(), 42);
}

TEST(JsonRead, TextPositionIsOneBased) {
  const TextPosition at = textPosition("ab\ncd", 4);
  EXPECT_EQ(at.line, 2);
  EXPECT_EQ(at.column, 2);
}

}  // namespace
}  // namespace btf
