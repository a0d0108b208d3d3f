#include "pipeline/core/synth/body.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/motion/skeleton.h"
#include "pipeline/core/synth/gait.h"

namespace comand::synth {
namespace {

TEST(ForwardKinematics, IdentityGivesTheRawOffsetRestPose) {
  std::array<Mat3, kNumJoints> local;
  local.fill(Mat3::Identity());
  const auto pos = ForwardKinematics(Vec3(0.0, 1.0, 0.0), local);
  EXPECT_NEAR(
      pos[1].x(), motion::kTargetBoneLengths[1], 1e-7);  // left hip at +X
  EXPECT_NEAR(
      pos[2].x(), -motion::kTargetBoneLengths[2], 1e-7);  // right hip at −X
  EXPECT_NEAR(pos[10].z() - pos[7].z(),
              motion::kTargetBoneLengths[10],
              1e-7);  // foot forward
  EXPECT_NEAR(
      pos[4].y(), 1.0 - motion::kTargetBoneLengths[4], 1e-7);  // leg down
}

TEST(SolvePose, PutsAnklesExactlyOnReachableTargets) {
  Style style;
  BodyTargets t = StandingPose(style);
  t.yaw = 0.4;
  t.roll = 0.05;
  t.foot[kLeft].ankle += Vec3(0.1, 0.25, 0.3);  // a raised, forward foot
  t.foot[kRight].ankle += Vec3(-0.05, 0.0, -0.1);
  t.root.y() -= 0.1;
  const SolvedPose pose = SolvePose(t);
  EXPECT_LT((pose.positions[7] - t.foot[kLeft].ankle).norm(), 1e-9);
  EXPECT_LT((pose.positions[8] - t.foot[kRight].ankle).norm(), 1e-9);
  const auto fk = ForwardKinematics(pose.root, pose.local);
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_LT((fk[j] - pose.positions[j]).norm(), 1e-9);
}

TEST(SolvePose, WristIkReachesTarget) {
  Style style;
  BodyTargets t = StandingPose(style);
  const Vec3 target = t.root + Vec3(0.15, 0.4, 0.35);
  t.arm[kLeft].wrist_target = target;
  t.arm[kLeft].ik_weight = 1.0;
  const SolvedPose pose = SolvePose(t);
  EXPECT_LT((pose.positions[20] - target).norm(), 1e-9);
}

TEST(EnforceLegReach, LowersThePelvisForPlantedFeet) {
  Style style;
  std::vector<BodyTargets> frames(5, StandingPose(style));
  for (BodyTargets& f : frames) f.root.y() += 0.2;  // legs cannot reach
  std::vector<std::array<bool, 2>> planted(5, {true, true});
  EnforceLegReach(planted, &frames);
  for (const BodyTargets& f : frames) {
    const SolvedPose pose = SolvePose(f);
    EXPECT_LT((pose.positions[7] - f.foot[kLeft].ankle).norm(), 1e-9);
    EXPECT_LT((pose.positions[8] - f.foot[kRight].ankle).norm(), 1e-9);
  }
}

TEST(RootPath, IntegratesSpeedAndTurn) {
  const RootPath path(
      0.0,
      2.0,
      Vec3::Zero(),
      0.0,
      [](double) { return 1.0; },
      [](double) { return 0.0; });
  EXPECT_NEAR(path.Position(1.5).z(), 1.5, 1e-9);
  EXPECT_NEAR(path.Position(1.5).x(), 0.0, 1e-12);
}

}  // namespace
}  // namespace comand::synth
