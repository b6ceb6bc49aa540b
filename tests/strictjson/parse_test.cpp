// tests/strictjson/parse_test.cpp: the strict parse (strictjson/reader.h): duplicate keys, nesting, syntax errors.
#include "strictjson/reader.h"

#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

std::string errorOf(const std::string& text, const std::string& source = "f.json")
{
    try {
        strictjson::parse(text, source);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(StrictParse, AKeyGivenTwiceIsRefusedWithItsKeyPath)
{
    // nlohmann keeps the last silently: {"a": 1, "a": 2} would read as {"a": 2}.
    EXPECT_EQ(errorOf(R"({"a": 1, "a": 2})"), "f.json: a: key given twice; expected each key once");
    EXPECT_EQ(errorOf(R"({"ga": {"elites": 1, "population": 4, "elites": 2}})"),
              "f.json: ga.elites: key given twice; expected each key once");
    EXPECT_EQ(errorOf(R"({"stages": [{"name": "a"}, {"name": "b", "task": {}, "name": "c"}]})"),
              "f.json: stages[1].name: key given twice; expected each key once");
    EXPECT_EQ(errorOf(R"([[1, 2], [3, {"x": [], "x": null}]])"),
              "f.json: [1][1].x: key given twice; expected each key once");
    // The same key in two objects, and an object after a list in a list, are fine.
    EXPECT_EQ(errorOf(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [[], {"k": 3}, {"k": 4}]})"), "");
    EXPECT_EQ(strictjson::parse(R"({"a": {"k": 1}, "b": [{"k": 2}]})", "f.json")["b"][0]["k"], 2);
}

TEST(StrictParse, SyntaxErrorsAndDepthAreNamedInTheProjectsWords)
{
    const std::string truncated = errorOf(R"({"a": [1, 2)");
    EXPECT_EQ(truncated.rfind("f.json: not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << truncated;
    EXPECT_EQ(truncated.find("[json.exception"), std::string::npos) << truncated;
    EXPECT_EQ(errorOf("[1e999]"), "f.json: not valid JSON: number overflow parsing '1e999'");
    const std::string deep(strictjson::kMaxJsonDepth + 1, '[');
    EXPECT_EQ(errorOf(deep),
              "f.json: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    // No source: no prefix (a document inside another, whose reader adds its own).
    EXPECT_EQ(errorOf(R"({"a": 1, "a": 1})", ""), "a: key given twice; expected each key once");
}

}  // namespace
