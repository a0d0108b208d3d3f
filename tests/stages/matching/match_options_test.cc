#include "stages/matching/match_options.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::matching {
namespace {

TEST(MatchOptions, DefaultsPass) {
  const MatchOptions o;
  EXPECT_EQ(o.trees, 4);
  EXPECT_EQ(o.checks, 1024);
  EXPECT_FALSE(o.exact);
  EXPECT_EQ(o.k, 5);
  EXPECT_NO_THROW(o.Check(ConfigNode::Detached("code", "generate")));
}

TEST(MatchOptions, ReadsItsKeysOnly) {
  const Config config = Config::FromString(
      "test.yaml",
      "generate:\n  flann_trees: 8\n  flann_checks: 64\n  match_exact: true\n"
      "  match_k: 3\n  seconds: 4\n");
  const ConfigNode node = config.Section("generate");
  const MatchOptions o = ReadMatchOptions(node);  // `seconds` is not its key
  EXPECT_EQ(o.trees, 8);
  EXPECT_EQ(o.checks, 64);
  EXPECT_TRUE(o.exact);
  EXPECT_EQ(o.k, 3);
  // The caller rejects unknown keys with its own list plus ours.
  std::vector<std::string> allowed = MatchOptionFields().Keys();
  EXPECT_EQ(allowed,
            (std::vector<std::string>{
                "flann_trees", "flann_checks", "match_exact", "match_k"}));
  EXPECT_THROW(node.RejectUnknownKeys(allowed), InputError);
  allowed.push_back("seconds");
  EXPECT_NO_THROW(node.RejectUnknownKeys(allowed));
}

TEST(MatchOptions, AbsentKeysKeepDefaults) {
  const Config config =
      Config::FromString("test.yaml", "generate:\n  match_k: 2\n");
  const MatchOptions o = ReadMatchOptions(config.Section("generate"));
  EXPECT_EQ(o.trees, 4);
  EXPECT_EQ(o.checks, 1024);
  EXPECT_EQ(o.k, 2);
}

TEST(MatchOptions, RejectsEachRule) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"flann_trees: 0", "generate.flann_trees"},
      {"flann_checks: 0", "generate.flann_checks"},
      {"match_k: 0", "generate.match_k"},
      {"match_exact: maybe", "generate.match_exact"},
  };
  for (const auto& [line, key] : cases) {
    const Config config =
        Config::FromString("test.yaml", "generate:\n  " + line + "\n");
    try {
      ReadMatchOptions(config.Section("generate"));
      FAIL() << line;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), key) << e.what();
      EXPECT_EQ(e.source(), "test.yaml:2") << e.what();
    }
  }
}

}  // namespace
}  // namespace comand::matching
