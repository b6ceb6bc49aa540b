// tests/strictjson/reader_test.cpp: objects checked against their keys and typed values (strictjson/reader.h).
#include "strictjson/reader.h"

#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

using strictjson::json;

template <typename Body>
std::string errorOf(Body&& body)
{
    try {
        body();
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(StrictReader, ErrorsNameTheSourceTheKeyPathAndWhatWasGot)
{
    const strictjson::Reader r("f.json");
    const json j = json::parse(R"({"layers": [{"hidden": 1.5, "name": 3}], "extra": true})");
    EXPECT_EQ(errorOf([&] { strictjson::Object(r, j, "", {"layers"}); }),
              "f.json: extra: unknown key; expected one of layers");
    const strictjson::Object o(r, j, "", {"layers", "extra"});
    const json& layers = strictjson::asList(r, o.require("layers"), o.path("layers"), 10);
    const strictjson::Object layer(r, layers[0], strictjson::item(o.path("layers"), 0), {"hidden", "name"});
    EXPECT_EQ(errorOf([&] { strictjson::asInt(r, layer.require("hidden"), layer.path("hidden"), 0, 64); }),
              "f.json: layers[0].hidden: expected an integer in 0..64, got 1.5");
    EXPECT_EQ(errorOf([&] { strictjson::asString(r, layer.require("name"), layer.path("name")); }),
              "f.json: layers[0].name: expected a string, got 3");
    EXPECT_EQ(errorOf([&] { layer.require("inputs"); }), "f.json: layers[0].inputs: missing key");
    EXPECT_EQ(errorOf([&] { strictjson::asList(r, layers, "layers", 0); }),
              "f.json: layers: expected at most 0 entries, got 1");
    EXPECT_EQ(errorOf([&] { strictjson::asStringList(r, json::parse(R"(["a", 2])"), "inputs"); }),
              "f.json: inputs[1]: expected a string, got 2");
}

TEST(StrictReader, AFileOfAnotherKindIsNamedAsSuchWhenTheReaderKnowsTheKinds)
{
    const auto kindOf = [](const json& j) -> std::string { return j.contains("genome") ? "a controller file" : ""; };
    const strictjson::Reader r("best.json", strictjson::Writer::User, "an experiment file", kindOf);
    const json controller = json::parse(R"({"genome": {}})");
    EXPECT_EQ(errorOf([&] { strictjson::Object(r, controller, "", {"stages"}); }),
              "best.json: this is a controller file; expected an experiment file");
    // Without the kinds, the first unknown key.
    const strictjson::Reader plain("best.json");
    EXPECT_EQ(errorOf([&] { strictjson::Object(plain, controller, "", {"stages"}); }),
              "best.json: genome: unknown key; expected one of stages");
}

}  // namespace
