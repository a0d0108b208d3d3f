// `comand features`, `recover` and `bvh` end to end on the shared data.

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "pipeline/core/npy_io.h"
#include "tests/testing/test_util.h"

namespace comand {
namespace {

using testing::CommandResult;

CommandResult Comand(const std::string& args) {
  return testing::RunComand(args);
}

double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(double(a[i]) - b[i]));
  return m;
}

TEST(MotionCommands, RecoverReproducesOfficialNewJoints) {
  const std::string out = testing::TestDir() + "/joints.npy";
  const CommandResult r = Comand(
      "recover --features " +
      testing::SharedPath("data/humanml3d-sample/new_joint_vecs/012314.npy") +
      " --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<int64_t> shape;
  const auto ours = ReadNpyAsFloat(out, {170, 22, 3}, true, &shape);
  const auto ref = ReadNpyAsFloat(
      testing::SharedPath("data/humanml3d-sample/new_joints/012314.npy"),
      {},
      true,
      nullptr);
  EXPECT_LT(MaxAbsDiff(ours, ref), 1e-5);
}

TEST(MotionCommands, FeaturesReproduceGoldenB) {
  // Golden (b): process_file on new_joints/012314 widened to float64.
  const std::string dir = testing::TestDir();
  const auto joints = ReadNpyAsDouble(
      testing::SharedPath("data/humanml3d-sample/new_joints/012314.npy"),
      {},
      true,
      nullptr);
  WriteNpyF64(dir + "/in.npy", {170, 22, 3}, joints.data());
  const CommandResult r =
      Comand("features --joints " + dir + "/in.npy --out " + dir + "/f.npy");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto ours = ReadNpyAsFloat(dir + "/f.npy", {169, 263}, true, nullptr);
  const auto ref = ReadNpyAsFloat(
      testing::SharedPath("data/humanml3d-sample/golden/b_features.npy"),
      {},
      true,
      nullptr);
  EXPECT_LT(MaxAbsDiff(ours, ref),
            5e-5);  // the rot6d tolerance of golden/README.md
}

TEST(MotionCommands, FeaturesRejectBadInputNamingTheFile) {
  const std::string dir = testing::TestDir();
  const float one[66] = {0};
  WriteNpyF32(dir + "/one.npy", {1, 22, 3}, one);
  CommandResult r =
      Comand("features --joints " + dir + "/one.npy --out " + dir + "/f.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(dir + "/one.npy: need at least 2 frames"),
            std::string::npos)
      << r.output;
  const float wrong[10] = {0};
  WriteNpyF32(dir + "/wrong.npy", {2, 5}, wrong);
  r = Comand("features --joints " + dir + "/wrong.npy --out " + dir + "/f.npy");
  EXPECT_NE(
      r.output.find("expected joint positions of shape [T, 22, 3], got [2, 5]"),
      std::string::npos)
      << r.output;
  std::vector<float> nan(2 * 66, 0.f);
  nan[70] = NAN;
  WriteNpyF32(dir + "/nan.npy", {2, 22, 3}, nan.data());
  r = Comand("features --joints " + dir + "/nan.npy --out " + dir + "/f.npy");
  EXPECT_NE(r.output.find("non-finite value"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir + "/f.npy").good());  // nothing written
}

TEST(MotionCommands, BvhMatchesSkeletonReferenceAt20Fps) {
  const std::string out = testing::TestDir() + "/walk.npy";
  const CommandResult r = Comand(
      "bvh --in " +
      testing::SharedPath(
          "data/bandai/dataset-1/data/dataset-1_walk_normal_001.bvh.gz") +
      " --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<int64_t> shape;
  const auto j = ReadNpyAsFloat(out, {}, true, &shape);
  EXPECT_EQ(shape,
            (std::vector<int64_t>{
                130, 22, 3}));  // 195 frames at 30 fps -> 130 at 20 fps
  // SKELETON.md §8, frame 0: pelvis (-0.0171, 0.9027, -4.0712), right wrist
  // (-0.2503, 0.8442, -4.0073).
  EXPECT_NEAR(j[0], -0.0171, 1e-4);
  EXPECT_NEAR(j[1], 0.9027, 1e-4);
  EXPECT_NEAR(j[2], -4.0712, 1e-4);
  EXPECT_NEAR(j[21 * 3 + 0], -0.2503, 1e-4);
  EXPECT_NEAR(j[21 * 3 + 2], -4.0073, 1e-4);
}

TEST(MotionCommands, BvhRejectsMalformedFile) {
  const std::string dir = testing::TestDir();
  std::ofstream(dir + "/bad.bvh")
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Qrotation\n}\n";
  const CommandResult r =
      Comand("bvh --in " + dir + "/bad.bvh --out " + dir + "/o.npy");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(dir + "/bad.bvh:5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown channel 'Qrotation'"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace comand
