// ParseJsonText (runtime/internal/json/json_field.h): the same document and the same syntax
// errors as nlohmann::json::parse, duplicate keys named by their object's path. Its cost (linear in the entries; an array of objects
// was quadratic with nlohmann's parser callback) is measured by bench/runtime_bench.cc
// BM_ParseArrayOfObjects, not asserted here: no test asserts a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm::detail {
namespace {

std::string ErrorOf(const std::string& text, const std::string& where) {
  try {
    ParseJsonText(text, where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParseJsonText, BuildsTheSameDocumentAsNlohmannParse) {
  const std::vector<std::string> texts = {
      R"({"format": "x", "version": 1, "a": [1, -2, 3.5, 1e308, 4.9e-324, -0.0, 18446744073709551615],
          "b": {"c": [[], {}, [{}], {"d": null}], "e": true, "f": false},
          "s": "tab\t \u00e9 \"q\" \\", "empty": "", "nested": [[[[1]]], {"k": [{"l": {"m": 2}}]}]})",
      R"([{"t": 0, "p": [0, 0, 0]}, {"t": 1, "p": [1, 2, 3]}, {"t": 2, "p": [4, 5, 6]}])",
      "42", "\"text\"", "null", "[]", "{}", " \n[1,\n2]\n "};
  for (const std::string& text : texts) {
    EXPECT_EQ(ParseJsonText(text, "f.json"), nlohmann::json::parse(text)) << text;
  }
  const nlohmann::json numbers = ParseJsonText("[-7, 7, 7.0, 18446744073709551615]", "f.json");
  EXPECT_TRUE(numbers[0].is_number_integer() && !numbers[0].is_number_unsigned());
  EXPECT_TRUE(numbers[1].is_number_unsigned());  // as nlohmann's parse: non-negative is unsigned
  EXPECT_TRUE(numbers[2].is_number_float());
  EXPECT_EQ(numbers[3].get<unsigned long long>(), 18446744073709551615ull);
}

TEST(ParseJsonText, SyntaxErrorsSayWhatNlohmannSays) {
  const std::vector<std::string> texts = {"",         "{",        "[1, 2",      "{\"a\" 1}",
                                          "[1] [2]",  "{\"a\":}", "1e999",      "[tru]",
                                          "\"\\x\"", "[1,]",     "{\"a\": 1,}", "\"open"};
  for (const std::string& text : texts) {
    std::string expected = "(no exception)";
    try {
      const nlohmann::json parsed = nlohmann::json::parse(text);
      (void)parsed;
    } catch (const nlohmann::json::exception& e) {
      expected = std::string("f.json: invalid JSON: ") + e.what();
    }
    EXPECT_EQ(ErrorOf(text, "f.json"), expected) << text;
  }
}

TEST(ParseJsonText, DuplicateKeysAreNamedByTheirObjectsPath) {
  EXPECT_EQ(ErrorOf(R"({"a": 1, "a": 2})", "f.json"), "f.json: duplicate key \"a\"");
  EXPECT_EQ(ErrorOf(R"({"w": [{"t": 0}, {"t": 1, "p": [1, {"x": 1, "x": 1}]}]})", "f.json"),
            "f.json.w[1].p[1]: duplicate key \"x\"");
  EXPECT_EQ(ErrorOf(R"({"a": {"b": 1}, "c": {"b": 1, "d": {}, "d": 2}})", "f.json"),
            "f.json.c: duplicate key \"d\"");
  // The same key in sibling objects is no duplicate.
  EXPECT_EQ(ParseJsonText(R"([{"a": 1}, {"a": 2}])", "f.json")[1]["a"], 2);
  EXPECT_EQ(ErrorOf(std::string("{\"a\": 1\0}", 10), "f.json"),
            "f.json: not a text file (a NUL byte at offset 7)");
}

}  // namespace
}  // namespace cdpm::detail
