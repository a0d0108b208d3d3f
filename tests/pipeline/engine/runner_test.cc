#include "pipeline/engine/runner.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "tests/pipeline/engine/fake_stages.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {
namespace fs = std::filesystem;

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestDir();
    testing::SetFakeCodeVersion("1");
  }
  void TearDown() override { testing::SetFakeCodeVersion("1"); }

  RunSummary Run(const std::vector<std::string>& sets = {},
                 const std::string& until = "",
                 const std::vector<std::string>& force = {}) {
    const Config config = Config::FromString("fake.yaml", yaml_, sets);
    Runner runner(registry_, config, {dir_, until, force});
    return runner.Run();
  }
  std::vector<std::string> StatusLines(
      const std::vector<std::string>& sets = {}) {
    const Config config = Config::FromString("fake.yaml", yaml_, sets);
    Runner runner(registry_, config, {dir_, "", {}});
    std::vector<std::string> lines;
    for (const auto& s : runner.Status()) lines.push_back(FormatStatus(s));
    return lines;
  }
  std::string Read(const std::string& rel) {
    return ReadFile(dir_ + "/" + rel);
  }

  std::string dir_;
  std::string yaml_ =
      "seed: 3\na:\n  value: 2\nb:\n  suffix: -x\nt:\n  steps: 4\n";
  Registry registry_ = testing::FakeRegistry();
};

using Names = std::vector<std::string>;

TEST_F(RunnerTest, NominalRunsEverythingThenReusesIt) {
  const RunSummary first = Run();
  EXPECT_EQ(first.ran, (Names{"a", "b", "t", "c"}));
  EXPECT_EQ(Read("c/c.txt"), "A:2-x|sum=6");
  const RunSummary second = Run();
  EXPECT_TRUE(second.ran.empty());
  EXPECT_EQ(second.reused, (Names{"a", "b", "t", "c"}));
  EXPECT_EQ(StatusLines(), (Names{"a done", "b done", "t done", "c done"}));
}

TEST_F(RunnerTest, StageJsonHasContentHashesOnly) {
  Run();
  const Json j = ReadJson(dir_ + "/b/stage.json");
  for (const char* key : {"stage",
                          "params_hash",
                          "inputs",
                          "outputs",
                          "code_version",
                          "summary"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["outputs"]["b.txt"], Sha256File(dir_ + "/b/b.txt"));
  EXPECT_EQ(j["inputs"]["a"], StageContentHash(dir_ + "/a"));
  EXPECT_EQ(j["params_hash"].get<std::string>().size(), 64u);
  const std::string text = Read("b/stage.json");
  EXPECT_EQ(text.find("seconds"), std::string::npos);
  EXPECT_NE(Read("b/timing.json").find("\"seconds\""), std::string::npos);
}

TEST_F(RunnerTest, ParameterChangeRerunsStageAndDependents) {
  Run();
  EXPECT_EQ(StatusLines({"a.value=5"})[0], "a stale: parameters changed");
  EXPECT_EQ(StatusLines({"a.value=5"})[1], "b stale: input a stale");
  const RunSummary s = Run({"a.value=5"});
  EXPECT_EQ(s.ran, (Names{"a", "b", "t", "c"}));
  EXPECT_EQ(Read("c/c.txt"), "A:5-x|sum=6");
}

TEST_F(RunnerTest, DownstreamParameterChangeKeepsUpstream) {
  Run();
  const RunSummary s = Run({"b.suffix=-y"});
  EXPECT_EQ(s.reused, (Names{"a", "t"}));
  EXPECT_EQ(s.ran, (Names{"b", "c"}));
}

TEST_F(RunnerTest, InputChangeMakesStageStale) {
  Run();
  // Rewrite a's output and its record as a different run of a would.
  Run({"a.value=7"}, "a");
  EXPECT_EQ(StatusLines()[0], "a stale: parameters changed");
  EXPECT_EQ(StatusLines({"a.value=7"})[1], "b stale: input a changed");
}

TEST_F(RunnerTest, CodeVersionChangeMakesStageStale) {
  Run();
  testing::SetFakeCodeVersion("2");
  EXPECT_EQ(StatusLines()[1], "b stale: code version changed (1 -> 2)");
  EXPECT_EQ(Run().ran, (Names{"b"}));  // same bytes: c stays valid
}

TEST_F(RunnerTest, ModifiedOutputIsDetected) {
  Run();
  std::ofstream(dir_ + "/a/a.txt") << "tampered";
  EXPECT_EQ(StatusLines()[0], "a stale: output a.txt modified");
  fs::remove(dir_ + "/t/t.txt");
  EXPECT_EQ(StatusLines()[2], "t stale: input a stale");
  EXPECT_EQ(Run().ran, (Names{"a", "t"}));
}

TEST_F(RunnerTest, ForceRerunsWithIdenticalOutputsLeavingUsersValid) {
  Run();
  const RunSummary s = Run({}, "", {"b"});
  EXPECT_EQ(s.ran, (Names{"b"}));
  EXPECT_EQ(s.reused, (Names{"a", "t", "c"}));
  EXPECT_EQ(Run({}, "", {"all"}).ran, (Names{"a", "b", "t", "c"}));
}

TEST_F(RunnerTest, UntilRunsOnlyTheClosure) {
  const RunSummary s = Run({}, "b");
  EXPECT_EQ(s.ran, (Names{"a", "b"}));
  EXPECT_FALSE(fs::exists(dir_ + "/t"));
  EXPECT_EQ(StatusLines()[2], "t missing");
}

TEST_F(RunnerTest, RejectsUnknownStageNames) {
  try {
    Run({}, "nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--until: unknown stage 'nope' (stages: a, b, t, c)");
  }
  EXPECT_THROW(Run({}, "", {"nope"}), InputError);
}

TEST_F(RunnerTest, RejectsUnknownSectionWithLine) {
  yaml_ += "windowz:\n  k: 1\n";
  try {
    Run();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 21), "fake.yaml:8: windowz:")
        << e.what();
  }
}

TEST_F(RunnerTest, FailedStageLeavesNoRecordAndResumes) {
  Run({}, "b");
  // t fails validation only at construction, so use a failing input instead:
  fs::remove(dir_ + "/b/b.txt");
  fs::create_directory(dir_ + "/b/b.txt");  // b cannot write its output now
  EXPECT_THROW(Run({"b.suffix=-z"}), InputError);
  EXPECT_FALSE(fs::exists(dir_ + "/b/stage.json"));
  EXPECT_EQ(StatusLines({"b.suffix=-z"})[1], "b missing");
  fs::remove(dir_ + "/b/b.txt");
  EXPECT_EQ(Run({"b.suffix=-z"}).ran, (Names{"b", "t", "c"}));
}

}  // namespace
}  // namespace comand
