// `comand ik` end to end (architecture.md §2).

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/motion/recover.h"
#include "pipeline/core/npy_io.h"
#include "tests/pipeline/core/motion/golden_util.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

using testing::RunComand;
using testing::TestDir;

// 30 decoded frames of 012314 as (30, 22, 3) float32 in `dir`.
std::string WriteSample(const std::string& dir, int frames = 30) {
  const RowMatrixXf joints =
      motion::RecoverFromRic(
          motion::testing::LoadSampleF32("new_joint_vecs/012314.npy"))
          .topRows(frames);
  const std::string path = dir + "/joints.npy";
  WriteNpyF32(path, {frames, 22, 3}, joints.data());
  return path;
}

TEST(IkCommand, WritesFeatures) {
  const std::string dir = TestDir();
  const std::string in = WriteSample(dir);
  for (const char* method : {"ceres", "analytic"}) {
    const std::string out = dir + "/" + method + ".npy";
    const testing::CommandResult r = RunComand("ik --joints " + in + " --out " +
                                               out + " --method " + method);
    ASSERT_EQ(r.status, 0) << r.output;
    std::vector<int64_t> shape;
    const std::vector<float> f = ReadNpyAsFloat(out, {29, 263}, true, &shape);
    EXPECT_EQ(f.size(), 29u * 263u);
  }
}

TEST(IkCommand, WritesBvh) {
  const std::string dir = TestDir();
  const std::string in = WriteSample(dir);
  const testing::CommandResult r =
      RunComand("ik --joints " + in + " --out " + dir + "/fit.bvh");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream file(dir + "/fit.bvh");
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str().rfind("HIERARCHY\nROOT pelvis", 0), 0u);
  EXPECT_NE(text.str().find("Frames: 30\n"), std::string::npos);
}

TEST(IkCommand, RejectsNaN) {
  const std::string dir = TestDir();
  std::vector<float> v(5 * 66, 0.5f);
  v[70] = std::numeric_limits<float>::quiet_NaN();
  WriteNpyF32(dir + "/nan.npy", {5, 22, 3}, v.data());
  const testing::CommandResult r =
      RunComand("ik --joints " + dir + "/nan.npy --out " + dir + "/o.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(dir + "/nan.npy"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected finite positions, got nan at frame 1, "
                          "joint 1 (left_hip), axis y"),
            std::string::npos)
      << r.output;
}

TEST(IkCommand, RejectsWrongJointCount) {
  const std::string dir = TestDir();
  std::vector<float> v(5 * 21 * 3, 0.5f);
  WriteNpyF32(dir + "/j21.npy", {5, 21, 3}, v.data());
  const testing::CommandResult r =
      RunComand("ik --joints " + dir + "/j21.npy --out " + dir + "/o.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(dir + "/j21.npy"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[5, 21, 3]"), std::string::npos) << r.output;
}

TEST(IkCommand, RejectsSingleFrame) {
  const std::string dir = TestDir();
  const std::string in = WriteSample(dir, 1);
  const testing::CommandResult r =
      RunComand("ik --joints " + in + " --out " + dir + "/o.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(in), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at least 2 frames, got 1"), std::string::npos)
      << r.output;
}

TEST(IkCommand, RejectsUnknownMethod) {
  const std::string dir = TestDir();
  const std::string in = WriteSample(dir);
  const testing::CommandResult r = RunComand("ik --joints " + in + " --out " +
                                             dir + "/o.npy --method lbfgs");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--method"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace comand
