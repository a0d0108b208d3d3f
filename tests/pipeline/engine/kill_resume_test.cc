// Kills a run with SIGKILL at many points (inside a writing stage and inside
// a training stage), resumes it, and checks that the final outputs hash
// exactly as an uninterrupted run's and that no corrupt artifact is left.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pipeline/core/json_io.h"
#include "pipeline/engine/runner.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

const char* kConfig =
    "seed: 1\n"
    "a:\n  value: 3\n  slow_bytes: 6000000\n"
    "t:\n  steps: 30\n  step_ms: 15\n";

// Runs the fake pipeline; kills it after `kill_after_ms` (< 0: never).
// Returns true when it ran to completion.
bool RunFake(const std::string& config,
             const std::string& work,
             int kill_after_ms) {
  return testing::RunProcess(
      {testing::BinaryDir() + "/tests/comand_fake_pipeline", config, work},
      kill_after_ms);
}

Json Outputs(const std::string& work) {
  Json all;
  for (const char* s : {"a", "b", "t", "c"})
    all[s] = ReadJson(work + "/" + s + "/stage.json")["outputs"];
  return all;
}

TEST(KillResume, EveryKillPointResumesToIdenticalHashes) {
  const std::string dir = testing::TestDir();
  const std::string config = dir + "/fake.yaml";
  std::ofstream(config) << kConfig;
  ASSERT_TRUE(RunFake(config, dir + "/clean", -1));
  const Json expected = Outputs(dir + "/clean");

  std::mt19937 rng(12345);
  int resumed_training = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::string work = dir + "/killed" + std::to_string(trial);
    // Several kills per trial, spread over stage a (HDF5 writing, ~0.25 s)
    // and stage t (30 checkpointed steps, ~0.5 s).
    for (int k = 0; k < 3; ++k) {
      const int ms = std::uniform_int_distribution<int>(20, 700)(rng);
      if (RunFake(config, work, ms)) break;
      // Whatever was left: no half-written artifact under a final name.
      for (const char* s : {"a", "t"}) {
        const fs::path json = fs::path(work) / s / "stage.json";
        if (fs::exists(json)) {
          EXPECT_NO_THROW(ReadJson(json.string()));
        }
      }
    }
    ASSERT_TRUE(RunFake(config, work, -1)) << "trial " << trial;
    EXPECT_EQ(Outputs(work), expected) << "trial " << trial;
    const Json t = ReadJson(work + "/t/timing.json");
    if (t["resumed_from"].get<int>() > 0) ++resumed_training;
  }
  // At least one kill landed inside training and the rerun resumed there.
  EXPECT_GT(resumed_training, 0);
}

}  // namespace
}  // namespace comand

namespace comand {
namespace {

// The real binary on the smoke config: killed inside ingest (generation and
// the HDF5 write), then resumed, the motion store hashes as a clean run's.
bool RunSmoke(const std::string& work, int kill_after_ms) {
  return testing::RunProcess({testing::BinaryDir() + "/comand",
                              "-q",
                              "run",
                              testing::SourceDir() + "/configs/smoke.yaml",
                              "--workdir",
                              work,
                              "--until",
                              "ingest"},
                             kill_after_ms);
}

TEST(KillResume, SmokeIngestResumesToIdenticalStore) {
  const std::string dir = testing::TestDir();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(RunSmoke(dir + "/clean", -1));
  const int clean_ms =
      static_cast<int>(std::chrono::duration<double, std::milli>(
                           std::chrono::steady_clock::now() - t0)
                           .count());
  const Json expected = ReadJson(dir + "/clean/ingest/stage.json")["outputs"];
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    const std::string work = dir + "/k" + std::to_string(trial);
    RunSmoke(
        work,
        std::uniform_int_distribution<int>(5, std::max(10, clean_ms))(rng));
    // A killed run leaves no store under the final name unless it is complete.
    if (fs::exists(work + "/ingest/motions.h5") &&
        fs::exists(work + "/ingest/stage.json")) {
      EXPECT_EQ(ReadJson(work + "/ingest/stage.json")["outputs"], expected);
    }
    ASSERT_TRUE(RunSmoke(work, -1));
    EXPECT_EQ(ReadJson(work + "/ingest/stage.json")["outputs"], expected)
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace comand
