// End-to-end checks of the `comand` binary: start-up time of commands that
// need no torch, the lazy libtorch plugin, and error exits.

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "tests/testing/test_util.h"

namespace comand {
namespace {

using testing::RunComand;

TEST(Command, BinaryDoesNotLinkLibtorch) {
  const std::string cmd = "readelf -d " + testing::BinaryDir() +
                          "/comand | grep NEEDED | grep -c torch";
  FILE* pipe = popen(cmd.c_str(), "r");
  char buf[16] = {0};
  fread(buf, 1, sizeof(buf) - 1, pipe);
  pclose(pipe);
  EXPECT_EQ(std::string(buf), "0\n");
}

TEST(Command, TorchInfoLoadsThePluginAndSetsThreads) {
  const testing::CommandResult r = RunComand("torch-info --threads 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("libtorch 1.13"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("threads 2"), std::string::npos) << r.output;
  const testing::CommandResult all = RunComand("torch-info --threads 0");
  EXPECT_NE(
      all.output.find("threads " +
                      std::to_string(std::thread::hardware_concurrency())),
      std::string::npos)
      << all.output;
}

TEST(Command, TorchInfoRejectsUnavailableCuda) {
  const testing::CommandResult r = RunComand("torch-info --device cuda");
  if (r.status == 0) GTEST_SKIP() << "CUDA is available here";
  EXPECT_NE(r.output.find("device"), std::string::npos) << r.output;
}

TEST(Command, SynthesisCommandsNeedARun) {
  const testing::CommandResult r =
      RunComand("generate --text hi --seconds 2 --out x.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--run"), std::string::npos) << r.output;
  const testing::CommandResult c = RunComand(
      "compose --run /nonexistent/run --timeline kick@0-2 --out x.npy");
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("not a directory"), std::string::npos) << c.output;
}

TEST(Command, EverySubcommandHasHelp) {
  for (const char* sub : {"run",
                          "status",
                          "features",
                          "recover",
                          "ik",
                          "bvh",
                          "metrics",
                          "generate",
                          "compose",
                          "embed",
                          "torch-info"}) {
    const testing::CommandResult r = RunComand(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Command, ConfigErrorsNameFileLineAndKey) {
  const std::string dir = testing::TestDir();
  std::ofstream(dir + "/bad.yaml") << "seed: 1\nthreads: many\n";
  const testing::CommandResult r = RunComand("status " + dir + "/bad.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(
      r.output.find(dir +
                    "/bad.yaml:2: threads: cannot parse 'many' as an integer"),
      std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace comand
