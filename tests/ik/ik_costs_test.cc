#include "ik/ik_costs.h"

#include <memory>
#include <vector>

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "ik/analytic_ik.h"

namespace comand::ik {
namespace {

// One frame of a posed skeleton: random unit local rotations, a root.
struct Frame {
  double root[3] = {0.3, 0.9, -0.2};
  double local[kQuatWidth];
  double positions[kPositionWidth];
};
Frame MakeFrame() {
  Frame f;
  for (int j = 0; j < kNumJoints; ++j) {
    // A fixed, non-trivial rotation per joint.
    Eigen::Vector4d q(1.0, 0.1 * j - 1.0, 0.05 * (j % 5), -0.07 * (j % 3));
    q.normalize();
    for (int k = 0; k < 4; ++k) f.local[4 * j + k] = q[k];
  }
  ForwardKinematicsFrame(f.root, f.local, f.positions);
  return f;
}

std::vector<double*> PositionBlocks(Frame* f, int joint) {
  const JointPath path = PositionPath(joint);
  std::vector<double*> blocks = {f->root};
  for (int i = 0; i < path.depth; ++i)
    blocks.push_back(f->local + 4 * path.joints[i]);
  return blocks;
}

TEST(PositionPath, WalksChainsFromTheRoot) {
  const JointPath wrist = PositionPath(motion::kRightWrist);
  ASSERT_EQ(wrist.depth, 7);
  const std::array<int, 7> joints = {3, 6, 9, 14, 17, 19, 21};
  const std::array<bool, 7> from_root = {
      true, false, false, true, false, false, false};
  EXPECT_EQ(wrist.joints, joints);
  EXPECT_EQ(wrist.from_root, from_root);
  EXPECT_EQ(PositionPath(0).depth, 0);
  EXPECT_EQ(RotationPath(motion::kRightWrist).depth, 4);
  EXPECT_EQ(RotationPath(motion::kHead).depth, 5);
}

TEST(JointPositionCost, ZeroAtGroundTruth) {
  Frame f = MakeFrame();
  for (int j = 0; j < kNumJoints; ++j) {
    std::unique_ptr<ceres::CostFunction> cost(
        CreateJointPositionCost(j, f.positions + 3 * j, f.local, 2.0));
    const std::vector<double*> blocks = PositionBlocks(&f, j);
    double residual[3];
    ASSERT_TRUE(cost->Evaluate(blocks.data(), residual, nullptr));
    for (double r : residual) EXPECT_NEAR(r, 0.0, 1e-12) << "joint " << j;
  }
}

TEST(JointPositionCost, GradientCheck) {
  Frame f = MakeFrame();
  const double target[3] = {0.1, 0.2, 0.3};
  for (int j : {0, 4, 12, 21}) {
    std::unique_ptr<ceres::CostFunction> cost(
        CreateJointPositionCost(j, target, f.local, 1.5));
    const std::vector<const ceres::Manifold*>* manifolds = nullptr;
    ceres::NumericDiffOptions numeric;
    ceres::GradientChecker checker(cost.get(), manifolds, numeric);
    ceres::GradientChecker::ProbeResults results;
    const std::vector<double*> blocks = PositionBlocks(&f, j);
    EXPECT_TRUE(checker.Probe(blocks.data(), 1e-7, &results))
        << "joint " << j << ": " << results.error_log;
  }
}

TEST(TwistCost, ZeroForSwingOnlyAndSeesTwist) {
  // The analytic IK is swing only: every bone has zero twist.
  double joints[kPositionWidth];
  Frame f = MakeFrame();
  for (int k = 0; k < kPositionWidth; ++k) joints[k] = f.positions[k];
  double local[kQuatWidth];
  AnalyticIkFrame(joints, f.local, local);
  for (int c = 1; c < kNumJoints; ++c) {
    std::unique_ptr<ceres::CostFunction> cost(CreateTwistCost(c, local, 1.0));
    const JointPath path = RotationPath(c);
    std::vector<double*> blocks;
    for (int i = 0; i < path.depth; ++i)
      blocks.push_back(local + 4 * path.joints[i]);
    double residual[4] = {1.0};  // sized for any cost (silences -Warray-bounds)
    ASSERT_TRUE(cost->Evaluate(blocks.data(), residual, nullptr));
    EXPECT_NEAR(residual[0], 0.0, 1e-12) << "joint " << c;
  }
  // Twisting the left elbow bone by 0.2 rad about its axis (−Y) shows.
  const double twist[4] = {std::cos(0.1), 0.0, -std::sin(0.1), 0.0};
  double twisted[4];
  QuatMul(local + 4 * motion::kLeftElbow, twist, twisted);
  for (int k = 0; k < 4; ++k) local[4 * motion::kLeftElbow + k] = twisted[k];
  std::unique_ptr<ceres::CostFunction> cost(
      CreateTwistCost(motion::kLeftElbow, local, 1.0));
  const JointPath path = RotationPath(motion::kLeftElbow);
  std::vector<double*> blocks;
  for (int i = 0; i < path.depth; ++i)
    blocks.push_back(local + 4 * path.joints[i]);
  double residual[4] = {0.0};
  ASSERT_TRUE(cost->Evaluate(blocks.data(), residual, nullptr));
  EXPECT_GT(std::abs(residual[0]), 0.05);
}

TEST(AccelerationCost, JacobianIsConstant) {
  AccelerationCost<3> cost(2.0);
  double a[3] = {1, 2, 3}, b[3] = {2, 2, 2}, c[3] = {0, 1, 5};
  const double* x[3] = {a, b, c};
  double residual[3], ja[9], jb[9], jc[9];
  double* jacobians[3] = {ja, jb, jc};
  ASSERT_TRUE(cost.Evaluate(x, residual, jacobians));
  EXPECT_DOUBLE_EQ(residual[0], 2.0 * (1 - 4 + 0));
  EXPECT_DOUBLE_EQ(residual[2], 2.0 * (3 - 4 + 5));
  EXPECT_DOUBLE_EQ(jb[0], -4.0);
  EXPECT_DOUBLE_EQ(jb[1], 0.0);
  EXPECT_DOUBLE_EQ(jc[8], 2.0);
}

}  // namespace
}  // namespace comand::ik
