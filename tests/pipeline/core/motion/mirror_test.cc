#include "pipeline/core/motion/mirror.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/skeleton.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::LoadSampleF32;
using testing::LoadSampleF64;

TEST(MirrorJoints, MatchesGoldenMirroredInput) {
  const RowMatrixXd b = LoadSampleF32("new_joints/012314.npy").cast<double>();
  const RowMatrixXd golden = LoadSampleF64("golden/f_input_mirrored.npy");
  EXPECT_EQ(MirrorJoints(b), golden);  // exact: a negation and a permutation
}

TEST(MirrorJoints, IsAnInvolution) {
  const RowMatrixXf b = LoadSampleF32("new_joints/012314.npy");
  EXPECT_EQ(MirrorJoints(MirrorJoints(b)), b);
}

TEST(MirrorJoints, SwapsAndNegates) {
  RowMatrixXd joints = RowMatrixXd::Zero(2, 66);
  for (int c = 0; c < 66; ++c) joints(1, c) = c + 1;
  const RowMatrixXd m = MirrorJoints(joints);
  // Left hip (1) takes the right hip (2) with x negated; spine1 (3) stays.
  EXPECT_EQ(m(1, 3 * kLeftHip), -(3 * kRightHip + 1));
  EXPECT_EQ(m(1, 3 * kLeftHip + 1), 3 * kRightHip + 2);
  EXPECT_EQ(m(1, 3 * kRightWrist + 2), 3 * kLeftWrist + 3);
  EXPECT_EQ(m(1, 3 * kSpine1), -(3 * kSpine1 + 1));
  EXPECT_EQ(m(1, 3 * kSpine1 + 2), 3 * kSpine1 + 3);
}

TEST(MirrorJoints, SwapsHandsOfSmplhArrays) {
  RowMatrixXd joints = RowMatrixXd::Zero(1, 156);
  for (int j = 0; j < 52; ++j) joints(0, 3 * j + 1) = j;
  const RowMatrixXd m = MirrorJoints(joints);
  EXPECT_EQ(m(0, 3 * 22 + 1),
            43);  // first left-hand joint ↔ first right-hand joint
  EXPECT_EQ(m(0, 3 * 43 + 1), 22);
  EXPECT_EQ(m(0, 3 * 49 + 1), 28);
  EXPECT_EQ(m(0, 3 * 1 + 1), 2);
}

TEST(MirrorJoints, RejectsOtherWidths) {
  try {
    const RowMatrixXd joints = RowMatrixXd::Zero(3, 65);
    MirrorJoints(joints, "joints/000001.npy");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "joints/000001.npy: joints: expected shape [T, 66] or [T, "
                 "156] (22 or 52 joints × xyz), got [3, 65]");
  }
}

}  // namespace
}  // namespace comand::motion
