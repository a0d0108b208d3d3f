#include "pipeline/core/mocap/fk.h"

#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace comand::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Root "Xrotation Yrotation Zrotation" (XYZ order), child "Zrotation
// Yrotation Xrotation" (ZYX order), grandchild without channels.
std::string OrderBvh(const std::string& frame) {
  return "HIERARCHY\n"
         "ROOT A\n{\n  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation "
         "Zrotation\n"
         "  JOINT B\n  {\n    OFFSET 1 0 0\n    CHANNELS 3 Zrotation Yrotation "
         "Xrotation\n"
         "    JOINT C\n    {\n      OFFSET 1 0 0\n"
         "      End Site\n      {\n        OFFSET 0 0 0\n      }\n    }\n  "
         "}\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.05\n" +
         frame + "\n";
}

Eigen::Vector3d Joint(const RowMatrixXd& positions, int frame, int joint) {
  return positions.row(frame).segment<3>(3 * joint).transpose();
}

TEST(AxisRotation, RightHanded) {
  EXPECT_TRUE(AxisRotation(2, 90).isApprox(
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  EXPECT_TRUE((AxisRotation(2, 90) * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((AxisRotation(0, 90) * Eigen::Vector3d::UnitY())
                  .isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((AxisRotation(1, 90) * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX()));
}

TEST(ComputeWorldPositions, ChannelOrderByHand) {
  // Root: Rx(90)·Ry(90)·Rz(0). Ry(90) takes +X to −Z and Rx(90) takes −Z to
  // +Y, so B = (0, 1, 0); the reverse product would give (0, 0, −1).
  // B: Rz(90)·Ry(90)·Rx(0) takes +X to −Z, and the root takes −Z to −X, so
  // C = B + (−1, 0, 0) = (−1, 1, 0).
  const BvhClip clip = ParseBvh(OrderBvh("0 0 0 90 90 0 90 90 0"), "order.bvh");
  const RowMatrixXd p = ComputeWorldPositions(clip);
  ASSERT_EQ(p.rows(), 1);
  ASSERT_EQ(p.cols(), 9);
  EXPECT_NEAR((Joint(p, 0, 0) - Eigen::Vector3d(0, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((Joint(p, 0, 1) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((Joint(p, 0, 2) - Eigen::Vector3d(-1, 1, 0)).norm(), 0, 1e-12);
}

TEST(ComputeWorldPositions, ChannelOrderGeneralAngles) {
  // Root position (1, 2, 3), XYZ angles (10, 20, 30); B's ZYX angles (40, 50,
  // 60).
  const BvhClip clip =
      ParseBvh(OrderBvh("1 2 3 10 20 30 40 50 60"), "order.bvh");
  const RowMatrixXd p = ComputeWorldPositions(clip);
  auto deg = [](double d) { return d * kPi / 180.0; };
  const Eigen::Matrix3d root =
      (Eigen::AngleAxisd(deg(10), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(deg(20), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(deg(30), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Matrix3d b =
      (Eigen::AngleAxisd(deg(40), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(deg(50), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(deg(60), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d t(1, 2, 3), x = Eigen::Vector3d::UnitX();
  EXPECT_NEAR((Joint(p, 0, 0) - t).norm(), 0, 1e-12);
  EXPECT_NEAR((Joint(p, 0, 1) - (t + root * x)).norm(), 0, 1e-12);
  EXPECT_NEAR(
      (Joint(p, 0, 2) - (t + root * x + root * b * x)).norm(), 0, 1e-12);

  const std::vector<Eigen::Isometry3d> world = ComputeWorldTransforms(clip, 0);
  ASSERT_EQ(world.size(), 3u);
  EXPECT_TRUE(world[1].linear().isApprox(root * b, 1e-12));
  EXPECT_TRUE(world[2].translation().isApprox(Joint(p, 0, 2), 1e-12));
}

TEST(LocalTranslation, PositionChannelsReplaceOffsetPerAxis) {
  BvhJoint joint;
  joint.offset = Eigen::Vector3d(5, 6, 7);
  joint.first_channel = 1;
  joint.channels = {BvhChannel::kYposition, BvhChannel::kZrotation};
  const double frame[] = {99, -2, 45};
  EXPECT_EQ(LocalTranslation(joint, frame), Eigen::Vector3d(5, -2, 7));
  EXPECT_TRUE(LocalRotation(joint, frame).isApprox(AxisRotation(2, 45)));
  joint.channels = {
      BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
  const double full[] = {0, 1, 2, 3};
  EXPECT_EQ(LocalTranslation(joint, full), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(LocalRotation(joint, full).isIdentity());
}

TEST(ComputeWorldPositions, HelperRootMovesItsSubtree) {
  // Like Bandai's joint_Root: the helper carries Zposition, the child's own
  // position channels replace its OFFSET, and both compose.
  const std::string text =
      "HIERARCHY\nROOT joint_Root\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      "  JOINT Hips\n  {\n    OFFSET 100 200 300\n"
      "    CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      "    End Site\n    {\n      OFFSET 0 0 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
      "0 0 78.817 0 0 0 -1.55042 92.2387 0.317572 0 0 0\n"
      "0 0 0 0 90 0 1 2 3 0 0 0\n";
  const RowMatrixXd p = ComputeWorldPositions(ParseBvh(text, "root.bvh"));
  EXPECT_NEAR(
      (Joint(p, 0, 1) - Eigen::Vector3d(-1.55042, 92.2387, 79.134572)).norm(),
      0,
      1e-9);
  // Frame 1: joint_Root turned 90° about X takes (1, 2, 3) to (1, −3, 2).
  EXPECT_NEAR((Joint(p, 1, 1) - Eigen::Vector3d(1, -3, 2)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace comand::mocap
