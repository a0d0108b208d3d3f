#include "pipeline/core/options.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand {
namespace {

struct Inner {
  double scale = 0.5;  // a sub-section key
  int level = 2;       // not a key
};

struct Embedded {
  int count = 3;            // key "pre_count"
  bool on = true;           // key "on"
  std::string label = "x";  // not in the params
};

struct Demo {
  int k = 30;
  int64_t window = 41;
  uint64_t seed = 7;
  double rate = 0.1;
  std::string mode = "a";
  std::vector<double> fractions = {0.5, 0.5};
  std::vector<int> sizes;
  std::vector<std::string> names = {"n"};
  bool flag = false;
  double derived = 0;  // not a key: 2 * rate
  Embedded embedded;
  Embedded grouped;
  Inner inner;
};

const OptionList<Embedded>& EmbeddedFields() {
  static const OptionList<Embedded> list =
      OptionList<Embedded>()
          .Add(COMAND_OPTION_KEY(Embedded, count, "pre_count", "items").Ge(1))
          .Add(COMAND_OPTION(Embedded, on, "switch"))
          .Add(COMAND_OPTION(Embedded, label, "a label").NotParam());
  return list;
}

const OptionList<Inner>& InnerFields() {
  static const OptionList<Inner> list =
      OptionList<Inner>()
          .Add(COMAND_OPTION(Inner, scale, "m per unit").Gt(0))
          .Add(COMAND_NOT_KEY(Inner, level, "set in code"));
  return list;
}

const OptionList<Demo>& DemoFields() {
  using O = Demo;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, k, "clusters").Gt(1))
          .Add(COMAND_OPTION(O, window, "frames").Ge(3).Odd("a centred window"))
          .Add(COMAND_OPTION(O, seed, "base seed"))
          .Add(COMAND_OPTION(O, rate, "1/s").Ge(0).Lt(1))
          .Add(COMAND_OPTION(O, mode, "the mode").OneOf({"a", "b"}))
          .Add(COMAND_OPTION(O, fractions, "shares").Documented("sum to 1"))
          .Add(COMAND_OPTION(O, sizes, "sizes"))
          .Add(COMAND_OPTION(O, names, "names"))
          .Add(COMAND_OPTION(O, flag, "a flag").Le(1))
          .Add(COMAND_NOT_KEY(O, derived, "2 * rate").InParams())
          .Embed(&O::embedded, EmbeddedFields())
          .EmbedAs(&O::grouped, EmbeddedFields(), "grouped")
          .Section("inner", &O::inner, InnerFields())
          .Derive([](O* o) { o->derived = 2 * o->rate; })
          .Params([](const O& o, Json* params) {
            if (o.mode == "b") params->erase("sizes");
          });
  return list;
}

Demo Read(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  const Config c = Config::FromString("x.yaml", yaml, sets);
  return DemoFields().Read(c.Section("demo"));
}

std::string ErrorOf(const std::string& yaml,
                    const std::vector<std::string>& sets = {}) {
  try {
    Read(yaml, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Options, AbsentKeysKeepTheDefaults) {
  const Demo d = Read("{}");
  EXPECT_EQ(d.k, 30);
  EXPECT_EQ(d.names, std::vector<std::string>{"n"});
  EXPECT_EQ(d.embedded.count, 3);
  EXPECT_EQ(d.inner.scale, 0.5);
  EXPECT_DOUBLE_EQ(d.derived, 0.2);
}

TEST(Options, ReadsEveryTypeAndSubSection) {
  const Demo d = Read(
      "demo:\n  k: 4\n  window: 5\n  seed: 9\n  rate: 0.5\n  mode: b\n"
      "  fractions: [0.25, 0.75]\n  sizes: [1, 2]\n  names: [p, q]\n"
      "  flag: true\n  pre_count: 8\n  on: false\n  label: y\n"
      "  inner:\n    scale: 2\n");
  EXPECT_EQ(d.k, 4);
  EXPECT_EQ(d.window, 5);
  EXPECT_EQ(d.seed, 9u);
  EXPECT_EQ(d.mode, "b");
  EXPECT_EQ(d.fractions, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(d.sizes, (std::vector<int>{1, 2}));
  EXPECT_EQ(d.names, (std::vector<std::string>{"p", "q"}));
  EXPECT_TRUE(d.flag);
  // Both embeddings read the same keys of the section.
  EXPECT_EQ(d.embedded.count, 8);
  EXPECT_EQ(d.grouped.count, 8);
  EXPECT_FALSE(d.embedded.on);
  EXPECT_EQ(d.embedded.label, "y");
  EXPECT_EQ(d.inner.scale, 2.0);
  EXPECT_EQ(d.inner.level, 2);
  EXPECT_DOUBLE_EQ(d.derived, 1.0);
}

TEST(Options, ParseErrorsNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf("demo:\n  k: ten\n"),
            "x.yaml:2: demo.k: cannot parse 'ten' as an integer");
  EXPECT_EQ(ErrorOf("demo:\n  inner:\n    scale: big\n"),
            "x.yaml:3: demo.inner.scale: cannot parse 'big' as a number");
}

TEST(Options, EachRangeRejectsWithItsMessage) {
  EXPECT_EQ(ErrorOf("demo:\n  k: 1\n"), "x.yaml:2: demo.k: must be > 1, got 1");
  EXPECT_EQ(ErrorOf("demo:\n  window: 1\n"),
            "x.yaml:2: demo.window: must be >= 3, got 1");
  EXPECT_EQ(ErrorOf("demo:\n  window: 40\n"),
            "x.yaml:2: demo.window: must be odd (a centred window), got 40");
  EXPECT_EQ(ErrorOf("demo:\n  rate: 1\n"),
            "x.yaml:2: demo.rate: must be < 1, got 1");
  EXPECT_EQ(ErrorOf("demo:\n  rate: -1\n"),
            "x.yaml:2: demo.rate: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf("demo:\n  mode: c\n"),
            "x.yaml:2: demo.mode: must be one of a | b, got 'c'");
  EXPECT_EQ(ErrorOf("demo:\n  pre_count: 0\n"),
            "x.yaml:2: demo.pre_count: must be >= 1, got 0");
  EXPECT_EQ(ErrorOf("demo:\n  inner:\n    scale: 0\n"),
            "x.yaml:3: demo.inner.scale: must be > 0, got 0");
}

TEST(Options, UnknownKeysAreRejected) {
  EXPECT_EQ(ErrorOf("demo:\n  kk: 3\n"),
            "x.yaml:2: demo.kk: unknown key (allowed: k, window, seed, rate, "
            "mode, fractions, sizes, names, flag, pre_count, on, label, "
            "pre_count, on, label, inner)");
  EXPECT_EQ(ErrorOf("demo:\n  derived: 3\n")
                .rfind("x.yaml:2: demo.derived: unknown key", 0),
            0u);
  EXPECT_EQ(ErrorOf("demo:\n  inner:\n    level: 3\n"),
            "x.yaml:3: demo.inner.level: unknown key (allowed: scale)");
}

TEST(Options, SetGoesThroughTheSameReading) {
  EXPECT_EQ(Read("{}", {"demo.inner.scale=3"}).inner.scale, 3.0);
  EXPECT_EQ(ErrorOf("{}", {"demo.window=4"}),
            "--set demo.window=4: demo.window: must be odd (a centred window), "
            "got 4");
  EXPECT_EQ(ErrorOf("{}", {"demo.typo=4"}).rfind("--set demo.typo=4: ", 0), 0u);
}

TEST(Options, ParamsJsonFollowsTheList) {
  const Demo d = Read("{}");
  EXPECT_EQ(DemoFields().ToJson(d).dump(),
            R"({"derived":0.2,"flag":false,"fractions":[0.5,0.5],)"
            R"("grouped":{"count":3,"on":true},"inner":{"scale":0.5},"k":30,)"
            R"("mode":"a","names":["n"],"on":true,"pre_count":3,"rate":0.1,)"
            R"("seed":7,"sizes":[],"window":41})");
  // The Params() hook: derived entries.
  const Demo b = Read("demo:\n  mode: b\n");
  EXPECT_FALSE(DemoFields().ToJson(b).contains("sizes"));
  // By field name (an embedded struct's own object).
  EXPECT_EQ(EmbeddedFields().ToJson(Embedded{}, /*by_name=*/true).dump(),
            R"({"count":3,"on":true})");
}

TEST(Options, DocRowsComeFromTheList) {
  const std::vector<OptionDoc> rows = DemoFields().Docs("demo");
  ASSERT_EQ(rows.size(), 16u);  // 9 own + 3 + 3 embedded + inner.scale
  EXPECT_EQ(rows[0].section, "demo");
  EXPECT_EQ(rows[0].key, "k");
  EXPECT_EQ(rows[0].type, "int");
  EXPECT_EQ(rows[0].default_value, "30");
  EXPECT_EQ(rows[0].range, "> 1");
  EXPECT_EQ(rows[0].doc, "clusters");
  EXPECT_EQ(rows[1].range, ">= 3, odd");
  EXPECT_EQ(rows[2].type, "uint64");
  EXPECT_EQ(rows[3].range, ">= 0, < 1");
  EXPECT_EQ(rows[4].type, "string");
  EXPECT_EQ(rows[4].default_value, "\"a\"");
  EXPECT_EQ(rows[4].range, "a | b");
  EXPECT_EQ(rows[5].type, "list of double");
  EXPECT_EQ(rows[5].default_value, "[0.5,0.5]");
  EXPECT_EQ(rows[5].range, "sum to 1");
  EXPECT_EQ(rows[6].type, "list of int");
  EXPECT_EQ(rows[7].type, "list of string");
  EXPECT_EQ(rows[8].type, "bool");
  EXPECT_EQ(rows[9].key, "pre_count");
  EXPECT_EQ(rows[15].section, "demo.inner");
  EXPECT_EQ(rows[15].key, "scale");
}

TEST(Options, ArityCountsTheMembers) {
  EXPECT_EQ(AggregateArity<Inner>(), 2u);
  EXPECT_EQ(AggregateArity<Embedded>(), 3u);
  EXPECT_EQ(AggregateArity<Demo>(), 13u);
  EXPECT_EQ(DemoFields().NumMembers(), AggregateArity<Demo>());
  EXPECT_EQ(InnerFields().NumMembers(), AggregateArity<Inner>());
  EXPECT_EQ(AggregateArity<GlobalOptions>(), 4u);
}

TEST(Options, GlobalDocsListTheTopLevelKeys) {
  const std::vector<OptionDoc> rows = GlobalOptionDocs();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].key, "device");
  EXPECT_EQ(rows[0].section, "");
  EXPECT_EQ(rows[3].key, "memory_limit_mb");
  EXPECT_EQ(rows[3].range, ">= 0");
}

}  // namespace
}  // namespace comand
