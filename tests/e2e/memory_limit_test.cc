// Resource bounds of the runner (issue #9): each stage's peak RSS in its
// timing.json, the top-level `memory_limit_mb` (validated like the other
// top-level keys), the refusal of a stage whose estimate exceeds the limit
// before anything is written, and the failure of a stage whose peak did.

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "pipeline/core/json_io.h"
#include "pipeline/engine/memory_estimate.h"
#include "pipeline/engine/runner.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

// A few seconds of ingest and windows: 24 synthetic clips of 2-3 s.
const char* kTinyConfig =
    "seed: 5\n"
    "threads: 2\n"
    "ingest:\n"
    "  source: synthetic\n"
    "  synthetic:\n"
    "    num_motions: 24\n"
    "    min_seconds: 2.0\n"
    "    max_seconds: 3.0\n"
    "windows:\n"
    "  train_stride: 5\n";

std::string WriteConfig(const std::string& dir, const std::string& extra) {
  const std::string path = dir + "/tiny.yaml";
  std::ofstream(path) << extra << kTinyConfig;
  return path;
}

std::string Message(const std::string& yaml) {
  try {
    Config::FromString("limits.yaml", yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MemoryLimit, ConfigAcceptsNonNegativeIntegersOnly) {
  EXPECT_EQ(Config::FromString("a.yaml", "seed: 1\n").global().memory_limit_mb,
            0);
  EXPECT_EQ(Config::FromString("a.yaml", "memory_limit_mb: 2048\n")
                .global()
                .memory_limit_mb,
            2048);
  EXPECT_EQ(Config::FromString("a.yaml", "memory_limit_mb: 0\n")
                .global()
                .memory_limit_mb,
            0);
  EXPECT_EQ(Message("seed: 1\nmemory_limit_mb: -1\n"),
            "limits.yaml:2: memory_limit_mb: must be >= 0, got -1");
  EXPECT_EQ(Message("memory_limit_mb: 1.5\n"),
            "limits.yaml:1: memory_limit_mb: cannot parse '1.5' as an integer");
  EXPECT_EQ(
      Message("memory_limit_mb: lots\n"),
      "limits.yaml:1: memory_limit_mb: cannot parse 'lots' as an integer");
  // --set goes through the same checks.
  try {
    Config::FromString("a.yaml", "", {"memory_limit_mb=-5"});
    ADD_FAILURE() << "a negative --set memory_limit_mb was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--set memory_limit_mb=-5: memory_limit_mb: must be >= 0, "
                 "got -5");
  }
}

TEST(MemoryLimit, LimitIsNotPartOfTheOutputs) {
  // Like `threads` and `device`, the limit changes no stage's outputs, so it
  // is left out of the merged config that the motion store records.
  const Config with = Config::FromString("a.yaml", "memory_limit_mb: 64\n");
  const Config without = Config::FromString("a.yaml", "");
  EXPECT_EQ(with.Dump(), without.Dump());
}

TEST(MemoryLimit, TinyLimitRefusesIngestAndWritesNothing) {
  const std::string dir = testing::TestDir();
  const std::string config = WriteConfig(dir, "memory_limit_mb: 1\n");
  const std::string work = dir + "/work";
  const auto r = testing::RunComand("-q run " + config + " --workdir " + work +
                                    " --until windows");
  EXPECT_EQ(r.status, 1) << r.output;
  // The message names the stage, the estimate and the limit, and where the
  // limit was set.
  EXPECT_NE(r.output.find(config + ":1: memory_limit_mb: stage ingest needs "
                                   "an estimated "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("more than the limit of 1 MB; not started"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(work + "/ingest")) << "the refused stage wrote";
}

TEST(MemoryLimit, LimitRefusesWindowsAfterIngestRanWithout) {
  const std::string dir = testing::TestDir();
  const std::string work = dir + "/work";
  const std::string config = WriteConfig(dir, "");
  const auto ok = testing::RunComand("-q run " + config + " --workdir " + work +
                                     " --until ingest");
  ASSERT_EQ(ok.status, 0) << ok.output;
  // Ingest is reused (no estimate for a reused stage); windows is refused.
  const auto r = testing::RunComand("-q run " + config + " --workdir " + work +
                                    " --until windows --set memory_limit_mb=1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--set memory_limit_mb=1: memory_limit_mb: stage "
                          "windows needs an estimated "),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(work + "/windows"));
  EXPECT_TRUE(fs::exists(work + "/ingest/stage.json"));
}

TEST(MemoryLimit, AbsentOrAmpleLimitRunsAndRecordsPeakRss) {
  const std::string dir = testing::TestDir();
  const std::string free_work = dir + "/free", limited_work = dir + "/limited";
  const auto free_run =
      testing::RunComand("run " + WriteConfig(dir, "") + " --workdir " +
                         free_work + " --until windows");
  ASSERT_EQ(free_run.status, 0) << free_run.output;
  // The stage's end line carries its peak.
  EXPECT_NE(free_run.output.find("windows: "), std::string::npos);
  EXPECT_NE(free_run.output.find(", peak RSS "), std::string::npos)
      << free_run.output;
  for (const char* stage : {"ingest", "windows"}) {
    const Json timing = ReadJson(free_work + "/" + stage + "/timing.json");
    ASSERT_TRUE(timing.contains("peak_rss_mb")) << timing.dump();
    EXPECT_GT(timing["peak_rss_mb"].get<double>(), 1.0) << stage;
    EXPECT_LT(timing["peak_rss_mb"].get<double>(), 4096.0) << stage;
    // Where the kernel lets a process reset its VmHWM, the peak is the
    // stage's own.
    if (ResetPeakRss()) EXPECT_EQ(timing["peak_rss_scope"], "stage") << stage;
    // Both stages estimate their needs from their inputs.
    ASSERT_TRUE(timing["memory_estimate_mb"].is_number()) << timing.dump();
    EXPECT_GT(timing["memory_estimate_mb"].get<double>(), 0.0) << stage;
  }
  const auto limited = testing::RunComand(
      "-q run " + WriteConfig(dir, "memory_limit_mb: 4096\n") + " --workdir " +
      limited_work + " --until windows");
  ASSERT_EQ(limited.status, 0) << limited.output;
  // The limit is no parameter: the same outputs.
  for (const char* stage : {"ingest", "windows"}) {
    EXPECT_EQ(ReadJson(limited_work + "/" + stage + "/stage.json")["outputs"],
              ReadJson(free_work + "/" + stage + "/stage.json")["outputs"])
        << stage;
  }
}

// A stage without an estimate that touches `bytes` of memory.
class HungryStage : public Stage {
 public:
  HungryStage(int64_t bytes, int64_t estimate)
      : bytes_(bytes), estimate_(estimate) {}
  const char* Name() const override { return "hungry"; }
  Json Params() const override { return {{"bytes", bytes_}}; }
  std::string CodeVersion() const override { return "1"; }
  int64_t EstimateMemoryBytes(const RunContext&) const override {
    return estimate_;
  }
  StageReport Run(const RunContext& ctx) override {
    std::vector<char> block(bytes_);
    std::memset(block.data(), 1, block.size());  // resident, not just mapped
    std::ofstream(ctx.stage_dir / "out.txt") << int(block[bytes_ / 2]);
    StageReport report;
    report.outputs = {"out.txt"};
    return report;
  }

 private:
  int64_t bytes_, estimate_;
};

Registry HungryRegistry(int64_t bytes, int64_t estimate) {
  return Registry({{"hungry", {}, false, [=](const Config&) {
                      return std::make_unique<HungryStage>(bytes, estimate);
                    }}});
}

TEST(MemoryLimit, StagePeakIsMeasuredAndAPeakOverTheLimitFails) {
  const std::string dir = testing::TestDir();
  if (!ResetPeakRss()) GTEST_SKIP() << "the kernel cannot reset VmHWM";
  const int64_t resident_mb = CurrentRssBytes() / memory::kMiB;
  ASSERT_GT(resident_mb, 0) << "no /proc/self/status";
  const int64_t block = 200 * memory::kMiB;
  // No limit: the peak of the stage (the 200 MB block) is recorded.
  {
    const Config config = Config::FromString("hungry.yaml", "");
    const Registry registry = HungryRegistry(block, 0);
    Runner(registry, config, {dir + "/free", "", {}}).Run();
    const Json timing = ReadJson(dir + "/free/hungry/timing.json");
    EXPECT_GE(timing["peak_rss_mb"].get<double>(), 200.0) << timing.dump();
  }
  // A limit above the resident memory but below the stage's peak.
  const Config config = Config::FromString(
      "hungry.yaml",
      "memory_limit_mb: " + std::to_string(resident_mb + 100) + "\n");
  const Registry registry = HungryRegistry(block, 0);
  try {
    Runner(registry, config, {dir + "/limited", "", {}}).Run();
    ADD_FAILURE() << "a stage over the limit succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "hungry.yaml:1: memory_limit_mb: stage hungry used "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("the stage is not marked complete"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/limited/hungry/stage.json"));
}

TEST(MemoryLimit, EstimateOverTheLimitIsRefusedBeforeTheFolderExists) {
  const std::string dir = testing::TestDir();
  const Config config =
      Config::FromString("hungry.yaml", "memory_limit_mb: 100000\n");
  const Registry registry =
      HungryRegistry(1 << 20, int64_t{200000} * memory::kMiB);
  try {
    Runner(registry, config, {dir + "/work", "", {}}).Run();
    ADD_FAILURE() << "the estimate was not checked";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stage hungry needs an estimated "
                                         "200000 MB"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("the limit of 100000 MB"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/work/hungry"));
}

}  // namespace
}  // namespace comand
