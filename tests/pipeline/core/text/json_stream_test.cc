#include "pipeline/core/text/json_stream.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "tests/testing/test_util.h"

namespace comand::text {
namespace {

std::string WriteJson(const std::string& text) {
  const std::string path = testing::TestDir() + "/doc.json";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Walks {"a": [1, -2.5e3, "x\"y"], "b": {...}, "c": "..."} at every chunk size.
TEST(JsonStream, Nominal) {
  const std::string path = WriteJson(
      " {\"a\" : [1, -2.5e3 ,\"x\\\"y\\\\z\\/\\n\"], \"skip\": {\"k\": [true, "
      "false, null, {}]},"
      "\"c\":\"caf\\u00e9 \\ud83d\\ude00 \xe2\x82\xac\", \"e\": []}\n");
  for (size_t chunk : {size_t{1}, size_t{2}, size_t{7}, size_t{4096}}) {
    JsonStream json(path, chunk);
    ASSERT_EQ(json.Peek(), JsonStream::Kind::kObject);
    json.BeginObject();
    std::string key, value;
    ASSERT_TRUE(json.NextKey(&key));
    EXPECT_EQ(key, "a");
    json.BeginArray();
    ASSERT_TRUE(json.NextElement());
    EXPECT_EQ(json.ReadInt64(), 1);
    ASSERT_TRUE(json.NextElement());
    EXPECT_EQ(json.ReadFloat(), -2500.0f);
    ASSERT_TRUE(json.NextElement());
    json.ReadString(&value);
    EXPECT_EQ(value, "x\"y\\z/\n");
    EXPECT_FALSE(json.NextElement());
    ASSERT_TRUE(json.NextKey(&key));
    EXPECT_EQ(key, "skip");
    json.SkipValue();
    ASSERT_TRUE(json.NextKey(&key));
    EXPECT_EQ(key, "c");
    json.ReadString(&value);
    EXPECT_EQ(value, "caf\xc3\xa9 \xf0\x9f\x98\x80 \xe2\x82\xac")
        << "chunk " << chunk;
    ASSERT_TRUE(json.NextKey(&key));
    EXPECT_EQ(key, "e");
    json.BeginArray();
    EXPECT_FALSE(json.NextElement());
    EXPECT_FALSE(json.NextKey(&key));
    json.ExpectEnd();
    EXPECT_EQ(json.Offset(), json.FileSize());
  }
}

TEST(JsonStream, ThrowsOnTruncation) {
  const std::string path = WriteJson("{\"a\": [1, 2");
  JsonStream json(path, 3);
  json.BeginObject();
  std::string key;
  json.NextKey(&key);
  EXPECT_EQ(ErrorOf([&] { json.SkipValue(); }),
            path + ": byte 11: unexpected end of file (truncated JSON?)");
  const std::string path2 = WriteJson("{\"ab");
  JsonStream json2(path2);
  json2.BeginObject();
  EXPECT_EQ(ErrorOf([&] { json2.NextKey(&key); }),
            path2 + ": byte 4: unexpected end of file (truncated JSON?)");
}

TEST(JsonStream, RejectsMalformedInput) {
  const auto skip_all = [](const std::string& text) {
    const std::string path = WriteJson(text);
    return ErrorOf([&] {
      JsonStream json(path);
      json.SkipValue();
      json.ExpectEnd();
    });
  };
  const std::string dir = testing::TestDir();  // WriteJson reuses this folder
  EXPECT_EQ(skip_all("[01]"), dir + "/doc.json: byte 3: bad number '01'");
  EXPECT_EQ(
      skip_all("[1 2]"),
      dir + "/doc.json: byte 3: expected ',' or ']' in an array, got '2'");
  EXPECT_EQ(skip_all("{\"a\" 1}"),
            dir + "/doc.json: byte 5: expected ':', got '1'");
  EXPECT_EQ(skip_all("[\"\\q\"]"),
            dir + "/doc.json: byte 4: bad escape '\\q' in a string");
  EXPECT_EQ(skip_all("[tru]"),
            dir + "/doc.json: byte 4: expected 'true', got ']'");
  EXPECT_EQ(
      skip_all("[] x"),
      dir + "/doc.json: byte 3: expected the end of the document, got 'x'");
  EXPECT_EQ(skip_all("[\"\\ud800\"]"),
            dir + "/doc.json: byte 8: expected '\\u', got '\"'");
  EXPECT_EQ(skip_all("[1.5]").size(), 0u);
}

TEST(JsonStream, ReadInt64RejectsFractions) {
  const std::string path = WriteJson("[2.0, 2.5]");
  JsonStream json(path);
  json.BeginArray();
  json.NextElement();
  EXPECT_EQ(json.ReadInt64(), 2);
  json.NextElement();
  EXPECT_EQ(ErrorOf([&] { json.ReadInt64(); }),
            path + ": byte 9: expected an integer, got '2.5'");
}

TEST(JsonStream, ThrowsOnMissingFile) {
  const std::string path = testing::TestDir() + "/none.json";
  EXPECT_EQ(ErrorOf([&] { JsonStream json(path); }),
            path + ": cannot open for reading");
}

}  // namespace
}  // namespace comand::text
