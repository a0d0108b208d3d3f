#include "ik/bvh_export.h"

#include <iostream>

#include <gtest/gtest.h>

#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/fk.h"
#include "pipeline/core/motion/recover.h"
#include "tests/pipeline/core/motion/golden_util.h"
#include "tests/testing/test_util.h"

namespace comand::ik {
namespace {

SkeletonMotion SampleFit() {
  const RowMatrixXd joints =
      motion::RecoverFromRic(
          motion::testing::LoadSampleF32("new_joint_vecs/012314.npy"))
          .cast<double>();
  return AnalyticIk(joints);
}

// SMPL-derived motion has a rigid pelvis and chest, so the BVH skeleton
// (per-clip offsets at the two branching joints) reproduces the fit.
TEST(ToBvhMotion, ReproducesFitPositions) {
  const SkeletonMotion m = SampleFit();
  const RowMatrixXd fit =
      ForwardKinematics(m.root_positions, m.local_rotations);
  const BvhMotion bvh = ToBvhMotion(m);
  const double mpjpe = Mpjpe(BvhPositions(bvh), fit);
  std::cout << "[ ik       ] BVH vs fit MPJPE " << 1e3 * mpjpe << " mm"
            << std::endl;
  EXPECT_LT(mpjpe, 2e-3);
  // Offsets keep the target bone lengths.
  for (int j = 1; j < kNumJoints; ++j) {
    EXPECT_NEAR(bvh.offsets.row(j).norm(), motion::kTargetBoneLengths[j], 1e-6);
  }
}

TEST(WriteFitBvh, FileReadsBackToTheSamePositions) {
  const SkeletonMotion m = SampleFit();
  const std::string path = testing::TestDir() + "/fit.bvh";
  WriteFitBvh(path, m);
  const mocap::BvhClip clip = mocap::ReadBvh(path);
  const RowMatrixXd file_positions = mocap::ComputeWorldPositions(clip) / 100.0;
  ASSERT_EQ(file_positions.rows(), m.root_positions.rows());
  ASSERT_EQ(file_positions.cols(), kPositionWidth);  // depth-first == index?
  // The file lists joints depth-first; map them back by name.
  RowMatrixXd by_index(file_positions.rows(), kPositionWidth);
  for (int k = 0; k < kNumJoints; ++k) {
    int j = 0;
    while (clip.joints[k].name != motion::kJointNames[j]) ++j;
    by_index.middleCols<3>(3 * j) = file_positions.middleCols<3>(3 * k);
  }
  const double mpjpe = Mpjpe(by_index, BvhPositions(ToBvhMotion(m)));
  EXPECT_LT(mpjpe, 1e-5);  // 6 decimals of centimetres and degrees
}

}  // namespace
}  // namespace comand::ik
