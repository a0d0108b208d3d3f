// `comand -q` reaches every stage, the torch stages in the plugin included
// (their copy of comand_core keeps log settings of its own): a quiet run on
// a terminal prints no progress line and no info line from any stage, while
// the same run without -q prints both.

#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "tests/testing/test_util.h"

namespace comand {
namespace {

// Runs `comand ARGS` with stderr on a pseudo-terminal (script(1)), where
// progress lines are drawn in place, and returns everything it printed.
std::string RunOnTerminal(const std::string& args) {
  const std::string command = testing::BinaryDir() + "/comand " + args;
  const testing::ProcessResult r = testing::RunCaptured(
      {"/usr/bin/script", "-qefc", command + " 2>&1", "/dev/null"});
  EXPECT_TRUE(r.exited && r.exit_code == 0) << r.Describe() << r.out << r.err;
  return r.out + r.err;
}

std::string Args(const std::string& flags, const std::string& work) {
  return flags + " run " + testing::SourceDir() + "/configs/smoke.yaml" +
         " --workdir " + work +
         " --until latents --force all --set ingest.synthetic.num_motions=12"
         " --set pae.steps=6";
}

TEST(Quiet, QuietRunPrintsNoProgressFromAnyStage) {
  const std::string work = testing::TestDir();
  const std::string normal = RunOnTerminal(Args("", work));
  // The torch stage's progress and info lines are there without -q ...
  ASSERT_NE(normal.find("pae ["), std::string::npos) << normal;
  ASSERT_NE(normal.find("=== latents ==="), std::string::npos) << normal;
  const std::string quiet = RunOnTerminal(Args("-q", work));
  // ... and gone with it: only warnings and errors remain (glog's W and E
  // lines; this tiny run warns that it has no validation motions).
  for (const char* line : {"ingest [", "pae [", "latents [", "===", "steps"})
    EXPECT_EQ(quiet.find(line), std::string::npos) << line << "\n" << quiet;
  EXPECT_FALSE(std::regex_search(
      quiet, std::regex("(^|\n)(\x1b\\[[0-9;]*m)?I[0-9]{8} ")))
      << quiet;
  EXPECT_TRUE(std::regex_search(
      normal, std::regex("(^|\n)(\x1b\\[[0-9;]*m)?I[0-9]{8} ")))
      << normal;
}

}  // namespace
}  // namespace comand
