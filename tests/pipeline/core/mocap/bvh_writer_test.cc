#include "pipeline/core/mocap/bvh_writer.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "pipeline/core/mocap/bvh.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/mocap/fk.h"
#include "pipeline/core/motion/skeleton.h"
#include "tests/testing/test_util.h"

namespace comand::mocap {
namespace {

using motion::kNumJoints;

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::uniform_real_distribution<double> angle(-3.1, 3.1), axis(-1.0, 1.0);
  const Eigen::Vector3d a(axis(*rng), axis(*rng), axis(*rng));
  return Eigen::AngleAxisd(angle(*rng), a.normalized()).toRotationMatrix();
}

// A random motion on the HumanML3D target skeleton and its joint positions.
struct Motion {
  RowMatrixXd offsets{kNumJoints, 3};
  RowMatrixXd root;
  RowMatrixXd rotations;
  RowMatrixXd positions;  // [T, 66] metres, by FK written out here
};

Motion RandomMotion(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  Motion m;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::array<float, 3> o = motion::TargetOffset(j);
    m.offsets.row(j) << o[0], o[1], o[2];
  }
  m.root.resize(frames, 3);
  m.rotations.resize(frames, 9 * kNumJoints);
  m.positions.resize(frames, 3 * kNumJoints);
  for (int t = 0; t < frames; ++t) {
    m.root.row(t) << coord(rng), coord(rng) + 2.0, coord(rng);
    std::array<Eigen::Matrix3d, kNumJoints> world;
    for (int j = 0; j < kNumJoints; ++j) {
      const Eigen::Matrix3d local = RandomRotation(&rng);
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
          m.rotations.row(t).data() + 9 * j) = local;
      const int p = motion::kParents[j];
      if (p < 0) {
        world[j] = local;
        m.positions.row(t).segment<3>(0) = m.root.row(t);
      } else {
        world[j] = world[p] * local;
        m.positions.row(t).segment<3>(3 * j) =
            m.positions.row(t).segment<3>(3 * p) +
            (world[p] * m.offsets.row(j).transpose()).transpose();
      }
    }
  }
  return m;
}

TEST(RotationToEulerZxy, Nominal) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d r = RandomRotation(&rng);
    const Eigen::Vector3d zxy = RotationToEulerZxy(r);
    const Eigen::Matrix3d back = AxisRotation(2, zxy[0]) *
                                 AxisRotation(0, zxy[1]) *
                                 AxisRotation(1, zxy[2]);
    EXPECT_LT((back - r).norm(), 1e-12);
    EXPECT_LE(std::abs(zxy[1]), 90.0);
  }
  EXPECT_LT((RotationToEulerZxy(AxisRotation(2, 30) * AxisRotation(0, 40) *
                                AxisRotation(1, 50)) -
             Eigen::Vector3d(30, 40, 50))
                .norm(),
            1e-12);
}

TEST(RotationToEulerZxy, GimbalLock) {
  const Eigen::Matrix3d r =
      AxisRotation(2, 20) * AxisRotation(0, 90) * AxisRotation(1, 35);
  const Eigen::Vector3d zxy = RotationToEulerZxy(r);
  EXPECT_NEAR(zxy[1], 90.0, 1e-6);
  EXPECT_EQ(zxy[2], 0.0);
  const Eigen::Matrix3d back = AxisRotation(2, zxy[0]) *
                               AxisRotation(0, zxy[1]) *
                               AxisRotation(1, zxy[2]);
  EXPECT_LT((back - r).norm(), 1e-6);
}

TEST(FormatHumanMl3dBvh, Layout) {
  const Motion m = RandomMotion(3, 1);
  const BvhClip clip =
      ParseBvh(FormatHumanMl3dBvh(m.offsets, m.root, m.rotations), "out.bvh");
  ASSERT_EQ(clip.joints.size(), static_cast<size_t>(kNumJoints));
  EXPECT_EQ(clip.joints[0].name, "pelvis");
  EXPECT_EQ(clip.joints[0].channels.size(), 6u);
  EXPECT_EQ(clip.joints[0].offset, Eigen::Vector3d::Zero());
  int end_sites = 0;
  for (size_t i = 1; i < clip.joints.size(); ++i) {
    const BvhJoint& joint = clip.joints[i];
    EXPECT_EQ(joint.channels.size(), 3u);
    EXPECT_EQ(joint.channels[0], BvhChannel::kZrotation);
    EXPECT_EQ(joint.channels[1], BvhChannel::kXrotation);
    EXPECT_EQ(joint.channels[2], BvhChannel::kYrotation);
    // The file's parent is the skeleton's parent.
    int target = -1;
    for (int j = 0; j < kNumJoints; ++j) {
      if (joint.name == motion::kJointNames[j]) target = j;
    }
    ASSERT_GE(target, 0) << joint.name;
    EXPECT_EQ(clip.joints[joint.parent].name,
              motion::kJointNames[motion::kParents[target]]);
    EXPECT_LT((joint.offset - 100.0 * m.offsets.row(target).transpose()).norm(),
              1e-5);
    end_sites += joint.has_end_site;
  }
  EXPECT_EQ(end_sites, 5);  // head, both feet, both wrists
  EXPECT_EQ(clip.frame_time, 0.05);
  EXPECT_EQ(clip.NumFrames(), 3);
}

TEST(FormatHumanMl3dBvh, RoundTripReproducesPositions) {
  const Motion m = RandomMotion(40, 2);
  const std::string path = testing::TestDir() + "/motion.bvh";
  WriteHumanMl3dBvh(path, m.offsets, m.root, m.rotations);
  BvhImportOptions options;
  options.mapping = "humanml3d";
  const RowMatrixXd joints =
      LoadBvhAsHumanMl3dJoints(path, options);  // 20 fps in and out
  ASSERT_EQ(joints.rows(), 40);
  ASSERT_EQ(joints.cols(), 66);
  EXPECT_LT((joints - m.positions).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((joints - m.positions).cwiseAbs().maxCoeff(),
            1e-6);  // 6 decimals in cm
}

}  // namespace
}  // namespace comand::mocap
