// Start-up time of the commands that need no libtorch (issue: < 50 ms).
// Its own binary, run serially: a timing test must not share the 2 cores.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include "tests/testing/test_util.h"

extern char** environ;

namespace comand {
namespace {

// Wall time of one run of `comand args...` (fork + exec + exit), in ms,
// with its output discarded.
double RunMs(const std::vector<std::string>& args) {
  const std::string exe = testing::BinaryDir() + "/comand";
  std::vector<char*> argv = {const_cast<char*>(exe.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  EXPECT_EQ(
      posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ),
      0);
  int status = 0;
  waitpid(pid, &status, 0);
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - t0)
                        .count();
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return ms;
}

TEST(Startup, NonTorchCommandsStartUnderFiftyMilliseconds) {
  const std::string dir = testing::TestDir();
  std::ofstream(dir + "/c.yaml") << "seed: 1\n";
  const std::vector<std::vector<std::string>> commands = {
      {"--help"},
      {"features", "--help"},
      {"status", dir + "/c.yaml", "--workdir", dir + "/w"}};
  for (const auto& args : commands) {
    double best = 1e9;
    for (int i = 0; i < 15; ++i) best = std::min(best, RunMs(args));
    std::printf(
        "start-up %-10s %6.1f ms (best of 15)\n", args[0].c_str(), best);
    RecordProperty("start_ms_" + args[0], std::to_string(best));
    EXPECT_LT(best, 50.0) << args[0];
  }
}

}  // namespace
}  // namespace comand
