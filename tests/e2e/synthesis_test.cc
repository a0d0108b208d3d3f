// `comand generate` and `comand compose` end to end (architecture.md §2):
// one smoke run (configs/smoke.yaml up to generate) shared by every test,
// then the commands on it.
//
// ctest runs each test in its own process, so the run lives in a fixed
// folder, <tmp>/comand_test/SynthesisSmokeRun, made under a file lock; a
// later `comand run` on it only re-runs stages that are out of date.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include "pipeline/core/json_io.h"
#include "pipeline/core/npy_io.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

namespace fs = std::filesystem;
using testing::RunComand;

// The work directory of the shared smoke run (made on first use).
const std::string& SmokeRun() {
  static const std::string dir = [] {
    const fs::path root = fs::temp_directory_path() / "comand_test";
    fs::create_directories(root);
    const fs::path run = root / "SynthesisSmokeRun";
    const int lock =
        open((root / "SynthesisSmokeRun.lock").c_str(), O_CREAT | O_RDWR, 0644);
    if (lock >= 0) flock(lock, LOCK_EX);
    // generate does not need the clusters, compose does: both targets.
    testing::CommandResult r;
    for (const char* until : {"clusters", "generate"}) {
      r = RunComand("-q run " + testing::SourceDir() +
                    "/configs/smoke.yaml --workdir " + run.string() +
                    " --until " + until);
      if (r.status != 0) break;
    }
    if (lock >= 0) close(lock);
    EXPECT_EQ(r.status, 0) << r.output;
    return run.string();
  }();
  return dir;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A cluster name of the run's table.
std::string SomeClusterName() {
  const Json report = ReadJson(SmokeRun() + "/clusters/report.json");
  return report["clusters"][0]["name"].get<std::string>();
}

class SynthesisTest : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = SmokeRun();
    ASSERT_TRUE(fs::exists(run_ + "/generate/matcher.h5"));
    dir_ = testing::TestDir();
  }
  std::string Out(const std::string& name) const { return dir_ + "/" + name; }
  std::string run_, dir_;
};

TEST_F(SynthesisTest, GenerateWritesMovingJoints) {
  const std::string out = Out("walk.npy");
  const testing::CommandResult r =
      RunComand("generate --run " + run_ +
                " --text 'a person walks forward' --seconds 2.4 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const NpyArray a = ReadNpy(out);
  EXPECT_EQ(a.dtype, DType::kFloat32);
  ASSERT_EQ(a.shape, (std::vector<int64_t>{40, 22, 3}));
  const float* v = a.Data<float>();
  double change = 0;
  for (int64_t i = 0; i < a.NumElements(); ++i) {
    ASSERT_TRUE(std::isfinite(v[i])) << i;
    if (i >= 66) change += std::abs(v[i] - v[i - 66]);
  }
  EXPECT_GT(change, 1e-3) << "the motion does not move";
}

TEST_F(SynthesisTest, GenerateRoundsSecondsHalfUp) {
  const std::string out = Out("half.npy");
  const testing::CommandResult r =
      RunComand("generate --run " + run_ +
                " --text 'a person jumps' --seconds 0.5 " + "--out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ReadNpy(out).shape, (std::vector<int64_t>{20, 22, 3}));
}

TEST_F(SynthesisTest, GenerateFeaturesGoThroughTheIk) {
  const std::string out = Out("f.npy");
  const testing::CommandResult r = RunComand(
      "generate --run " + run_ +
      " --text 'a person walks' --seconds 2.4 --features --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const NpyArray a = ReadNpy(out);
  ASSERT_EQ(a.shape, (std::vector<int64_t>{39, 263}));
  for (int64_t i = 0; i < a.NumElements(); ++i)
    ASSERT_TRUE(std::isfinite(a.Data<float>()[i])) << i;
}

TEST_F(SynthesisTest, GenerateBvhReadsBack) {
  const std::string bvh = Out("walk.bvh");
  const testing::CommandResult r =
      RunComand("generate --run " + run_ +
                " --text 'a person walks' --seconds 2.4 " + "--out " + bvh);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string back = Out("back.npy");
  const testing::CommandResult b =
      RunComand("bvh --in " + bvh + " --out " + back);
  ASSERT_EQ(b.status, 0) << b.output;
  const NpyArray a = ReadNpy(back);
  ASSERT_EQ(a.shape.size(), 3u);
  EXPECT_EQ(a.shape[0], 40);
}

TEST_F(SynthesisTest, MatchingChangesTheMotion) {
  const std::string plain = Out("plain.npy"), matched = Out("matched.npy");
  const std::string base =
      "generate --run " + run_ + " --text 'a person kicks' --seconds 3 --out ";
  ASSERT_EQ(RunComand(base + plain).status, 0);
  const testing::CommandResult r = RunComand(base + matched + " --match");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ReadNpy(matched).shape, (std::vector<int64_t>{60, 22, 3}));
  EXPECT_NE(ReadBytes(plain), ReadBytes(matched));
}

TEST_F(SynthesisTest, ComposeOneMotionFromATimeline) {
  const std::string name = SomeClusterName();
  const std::string spec =
      "'" + name + "@0-2,blank@2-3,\"a person jumps\"@3-5'";
  const std::string base =
      "compose --run " + run_ + " --timeline " + spec + " --out ";
  const std::string a = Out("a.npy"), b = Out("b.npy");
  const testing::CommandResult r = RunComand(base + a);
  ASSERT_EQ(r.status, 0) << r.output;
  const NpyArray joints = ReadNpy(a);
  ASSERT_EQ(joints.shape, (std::vector<int64_t>{100, 22, 3}));
  for (int64_t i = 0; i < joints.NumElements(); ++i)
    ASSERT_TRUE(std::isfinite(joints.Data<float>()[i])) << i;
  // The same seed (0 is the default) gives the same bytes.
  ASSERT_EQ(RunComand(base + b + " --seed 0").status, 0);
  EXPECT_EQ(ReadBytes(a), ReadBytes(b));
  // Other seeds draw other members of the cluster (it has several).
  bool differs = false;
  for (int seed = 1; seed <= 4 && !differs; ++seed) {
    const std::string c = Out("c" + std::to_string(seed) + ".npy");
    ASSERT_EQ(RunComand(base + c + " --seed " + std::to_string(seed)).status,
              0);
    differs = ReadBytes(a) != ReadBytes(c);
  }
  EXPECT_TRUE(differs);
}

TEST_F(SynthesisTest, ComposeClusterIdsAndBvh) {
  const std::string out = Out("c.bvh");
  const testing::CommandResult r =
      RunComand("compose --run " + run_ +
                " --timeline 'cluster:1@0-1.5,\"a person waves\"@2-3' --match "
                "--out " +
                out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string back = Out("back.npy");
  ASSERT_EQ(RunComand("bvh --in " + out + " --out " + back).status, 0);
  EXPECT_EQ(ReadNpy(back).shape[0], 60);
}

// Issue #8's figure in miniature: one command composes 9 s of three
// different cluster actions; the BVH parses back to the same 180 frames,
// its root path within a few centimetres of the .npy joints (IK on the
// target skeleton changes bone lengths, not the trajectory).
TEST_F(SynthesisTest, NineSecondsOfThreeActionsToBvhAndBack) {
  const Json report = ReadJson(run_ + "/clusters/report.json");
  std::string spec;
  for (int i = 0; i < 3; ++i) {
    spec += (i ? "," : "") + report["clusters"][i]["name"].get<std::string>() +
            "@" + std::to_string(3 * i) + "-" + std::to_string(3 * i + 3);
  }
  const std::string base =
      "compose --run " + run_ + " --timeline '" + spec + "' --seed 3 --out ";
  const std::string npy = Out("three.npy"), bvh = Out("three.bvh");
  testing::CommandResult r = RunComand(base + npy);
  ASSERT_EQ(r.status, 0) << r.output;
  r = RunComand(base + bvh);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string back = Out("three_back.npy");
  r = RunComand("bvh --in " + bvh + " --out " + back);
  ASSERT_EQ(r.status, 0) << r.output;
  const NpyArray joints = ReadNpy(npy), parsed = ReadNpy(back);
  ASSERT_EQ(joints.shape, (std::vector<int64_t>{180, 22, 3}));
  ASSERT_EQ(parsed.shape, joints.shape);
  double worst = 0;
  for (int64_t t = 0; t < 180; ++t) {
    double sq = 0;
    for (int d = 0; d < 3; ++d) {
      const double e =
          parsed.Data<float>()[t * 66 + d] - joints.Data<float>()[t * 66 + d];
      sq += e * e;
    }
    worst = std::max(worst, std::sqrt(sq));
  }
  EXPECT_LT(worst, 0.05) << "root distance, m";
}

TEST_F(SynthesisTest, BadTimelineWritesNothing) {
  const std::string out = Out("bad.npy");
  for (const std::string spec :
       {"'no such cluster name@0-2'", "'blank@0-2,blank@1-3'", "'@0-1'"}) {
    const testing::CommandResult r = RunComand(
        "compose --run " + run_ + " --timeline " + spec + " --out " + out);
    EXPECT_NE(r.status, 0) << spec;
    EXPECT_NE(r.output.find("--timeline"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << spec;
  }
}

TEST_F(SynthesisTest, BadArgumentsWriteNothing) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"generate --run " + run_ + " --text hi --seconds 2 --out " +
           Out("x.txt"),
       ".npy or .bvh"},
      {"generate --run " + run_ + " --text hi --seconds 0.4 --out " +
           Out("x.npy"),
       "--seconds"},
      {"generate --run " + dir_ + "/missing --text hi --seconds 2 --out " +
           Out("x.npy"),
       "--run"},
      {"generate --run " + dir_ + " --text hi --seconds 2 --out " +
           Out("x.npy"),
       "missing"},
      {"compose --run " + run_ + " --timeline blank@0-2 --out " + Out("x.bvh") +
           " --features",
       "--features"},
  };
  for (const Case& c : cases) {
    const testing::CommandResult r = RunComand(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos)
        << c.args << ": " << r.output;
  }
  for (const char* name : {"x.txt", "x.npy", "x.bvh"})
    EXPECT_FALSE(fs::exists(Out(name))) << name;
}

}  // namespace
}  // namespace comand
