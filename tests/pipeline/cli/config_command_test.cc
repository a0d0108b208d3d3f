// `comand config` (pipeline/cli/config_command.cc): the key table of every
// stage, and docs/config.md, which is its markdown output and must not drift.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/testing/test_util.h"

namespace comand {
namespace {

using testing::RunComand;

TEST(ConfigCommand, DocsConfigMdIsTheMarkdownOutput) {
  const testing::CommandResult r = RunComand("config --format markdown");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(std::string(COMAND_SOURCE_DIR) + "/docs/config.md");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(file.str(), r.output)
      << "docs/config.md is stale: regenerate it with\n"
         "  build/comand config --format markdown > docs/config.md";
}

TEST(ConfigCommand, ListsEveryStageInGraphOrder) {
  const testing::CommandResult r = RunComand("config");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string text = "\n" + r.output;
  size_t at = 0;
  for (const char* section : {"top level",
                              "ingest",
                              "windows",
                              "pae",
                              "latents",
                              "clusters",
                              "l2m",
                              "t2l",
                              "generate",
                              "ik",
                              "evaluator",
                              "evaluate",
                              "report"}) {
    const size_t next = text.find(std::string("\n") + section, at);
    EXPECT_NE(next, std::string::npos) << section;
    if (next != std::string::npos) at = next;
  }
  EXPECT_NE(r.output.find("pae.window_length"), std::string::npos);
  EXPECT_NE(r.output.find("ingest.bvh.scale"), std::string::npos);
  EXPECT_NE(r.output.find("memory_limit_mb"), std::string::npos);
}

TEST(ConfigCommand, OneStage) {
  const testing::CommandResult r = RunComand("config --stage clusters");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("clusters\n", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("clusters.k "), std::string::npos);
  EXPECT_EQ(r.output.find("pae."), std::string::npos);
}

TEST(ConfigCommand, UnknownStageListsTheStages) {
  const testing::CommandResult r = RunComand("config --stage pea");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("unknown stage (stages: ingest, windows, pae,"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace comand
