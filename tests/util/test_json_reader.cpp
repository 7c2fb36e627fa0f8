// tpgx::JsonReader, the one reader of JSON documents: every error is a ConfigError reading
// "ORIGIN: field 'PATH': reason", PATH the full path of the value that is wrong.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"

namespace tpgx {
namespace {

using nlohmann::json;

const std::string kOrigin = "doc.json";

// The message of the ConfigError `read` throws, or "" when it throws none.
std::string reader_error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const json kDoc = json::parse(R"({
  "name": "forest", "count": 7, "big": 18446744073709551615, "flag": true,
  "values": [1.5, "nan", "inf", "-inf", "x"],
  "nested": {"list": [{"id": 3}, {"id": -2}]}
})");

TEST(JsonReader, ReadsWhatIsThere) {
  const JsonReader in(kDoc, kOrigin);
  EXPECT_EQ(in["name"].string(), "forest");
  EXPECT_EQ(in["count"].integer(0, 10), 7);
  EXPECT_EQ(in["count"].uint64(), 7u);
  EXPECT_EQ(in["big"].uint64(), UINT64_MAX);
  EXPECT_TRUE(in["flag"].boolean());
  EXPECT_EQ(in["values"].array_size(), 5u);
  EXPECT_EQ(in["values"].at(0).real(), 1.5);
  EXPECT_TRUE(std::isnan(in["values"].at(1).number()));
  EXPECT_EQ(in["values"].at(2).number(), INFINITY);
  EXPECT_EQ(in["values"].at(3).number(), -INFINITY);
  EXPECT_EQ(in["nested"]["list"].at(0)["id"].integer(0, 9), 3);
  EXPECT_EQ(in["nested"]["list"].at(1)["id"].path(), "nested.list[1].id");
  EXPECT_TRUE(in.has("flag"));
  EXPECT_FALSE(in.has("missing"));
  EXPECT_FALSE(in["name"].has("x"));  // not an object: has nothing
}

TEST(JsonReader, EveryErrorNamesTheOriginAndTheFullPath) {
  const JsonReader in(kDoc, kOrigin);
  EXPECT_EQ(reader_error_of([&] { (void)in["nested"]["list"].at(1)["id"].integer(0, 9); }),
            "doc.json: field 'nested.list[1].id': must be in [0, 9], found -2");
  EXPECT_EQ(reader_error_of([&] { (void)in["nested"]["list"].at(1)["id"].uint64(); }),
            "doc.json: field 'nested.list[1].id': expected a non-negative integer, got -2");
  EXPECT_EQ(reader_error_of([&] { (void)in["nested"]["list"].at(2); }),
            "doc.json: field 'nested.list[2]': missing");
  EXPECT_EQ(reader_error_of([&] { (void)in["nested"]["name"]; }),
            "doc.json: field 'nested.name': missing");
  EXPECT_EQ(reader_error_of([&] { (void)in["name"].integer(0, 9); }),
            "doc.json: field 'name': expected an integer, got \"forest\"");
  EXPECT_EQ(reader_error_of([&] { (void)in["count"].string(); }),
            "doc.json: field 'count': expected a string, got 7");
  EXPECT_EQ(reader_error_of([&] { (void)in["count"].boolean(); }),
            "doc.json: field 'count': expected true or false, got 7");
  EXPECT_EQ(reader_error_of([&] { (void)in["values"].at(1).real(); }),
            "doc.json: field 'values[1]': expected a number, got \"nan\"");
  EXPECT_EQ(reader_error_of([&] { (void)in["values"].at(4).number(); }),
            "doc.json: field 'values[4]': expected a number (or \"nan\", \"inf\", \"-inf\")");
  EXPECT_EQ(reader_error_of([&] { (void)in["values"].array_size(4); }),
            "doc.json: field 'values': expected 4 elements, found 5");
  EXPECT_EQ(reader_error_of([&] { (void)in["name"].at(0); }),
            "doc.json: field 'name': expected an array");
  EXPECT_EQ(reader_error_of([&] { in["values"].expect_object(); }),
            "doc.json: field 'values': expected an object");
  EXPECT_EQ(reader_error_of([&] { in.fail("not a document"); }),
            "doc.json: field '(document)': not a document");
}

TEST(JsonReader, NumbersAboveInt64AreReportedAsWritten) {
  const JsonReader in(kDoc, kOrigin);
  EXPECT_EQ(reader_error_of([&] { (void)in["big"].integer(0, 256); }),
            "doc.json: field 'big': must be in [0, 256], found 18446744073709551615");
}

TEST(JsonReader, AllowOnlyNamesTheUnknownKey) {
  const JsonReader in(kDoc, kOrigin);
  static const char* const top[] = {"name", "count", "big", "flag", "values", "nested", nullptr};
  EXPECT_EQ(reader_error_of([&] { in.allow_only(top); }), "");
  static const char* const fewer[] = {"name", "count", "big", "flag", "values", nullptr};
  EXPECT_EQ(reader_error_of([&] { in.allow_only(fewer); }),
            "doc.json: field 'nested': unknown key");
  static const char* const none[] = {nullptr};
  EXPECT_EQ(reader_error_of([&] { in["nested"]["list"].at(0).allow_only(none); }),
            "doc.json: field 'nested.list[0].id': unknown key");
}

TEST(JsonReader, LongValuesAreQuotedShort) {
  const json doc = {{"v", std::string(500, 'a')}};
  const std::string what =
      reader_error_of([&] { (void)JsonReader(doc, kOrigin)["v"].integer(0, 1); });
  EXPECT_LT(what.size(), 150u) << what;
  EXPECT_NE(what.find("..."), std::string::npos) << what;
}

}  // namespace
}  // namespace tpgx
