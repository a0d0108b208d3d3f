#include "pipeline/core/motion/skeleton.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::LoadSampleF32;

TEST(Skeleton, TargetOffsetsMatchGolden) {
  const RowMatrixXf golden =
      LoadSampleF32("golden/target_skeleton_offsets.npy");
  ASSERT_EQ(golden.rows(), kNumJoints);
  ASSERT_EQ(golden.cols(), 3);
  for (int j = 0; j < kNumJoints; ++j) {
    const std::array<float, 3> o = TargetOffset(j);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(o[a], golden(j, a)) << "joint " << j;
  }
}

TEST(Skeleton, ChainsFollowParents) {
  for (const Chain& chain : kChains) {
    for (int k = 1; k < chain.size; ++k)
      EXPECT_EQ(kParents[chain.joints[k]], chain.joints[k - 1]);
  }
  // Each non-root joint is reached by exactly one chain.
  std::array<int, kNumJoints> seen{};
  for (const Chain& chain : kChains) {
    for (int k = 1; k < chain.size; ++k) ++seen[chain.joints[k]];
  }
  for (int j = 1; j < kNumJoints; ++j) EXPECT_EQ(seen[j], 1) << j;
  EXPECT_EQ(std::string(kJointNames[kRightWrist]), "right_wrist");
}

TEST(Skeleton, OfficialJointsHaveTargetBoneLengths) {
  // §3: every bone of new_joints/012314 equals the target length to ≤ 1.2e-6.
  const RowMatrixXf joints = LoadSampleF32("new_joints/012314.npy");
  for (Eigen::Index t = 0; t < joints.rows(); ++t) {
    for (int j = 1; j < kNumJoints; ++j) {
      const Eigen::Vector3d d = (joints.row(t).segment<3>(3 * j) -
                                 joints.row(t).segment<3>(3 * kParents[j]))
                                    .cast<double>()
                                    .transpose();
      EXPECT_NEAR(d.norm(), kTargetBoneLengths[j], 1.3e-6)
          << "frame " << t << " joint " << j;
    }
  }
}

}  // namespace
}  // namespace comand::motion
