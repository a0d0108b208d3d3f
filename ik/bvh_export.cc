#include "ik/bvh_export.h"

#include <array>
#include <vector>

#include <Eigen/SVD>
#include <glog/logging.h>

#include "pipeline/core/motion/rotation.h"

namespace comand::ik {
namespace {

using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Joints whose BVH rotation must serve several bones.
constexpr std::array<int, 2> kBranchJoints = {motion::kPelvis, motion::kSpine3};

std::vector<std::vector<int>> Children() {
  std::vector<std::vector<int>> children(kNumJoints);
  for (int j = 1; j < kNumJoints; ++j)
    children[motion::kParents[j]].push_back(j);
  return children;
}

// argmin_R Σ‖R·a_i − b_i‖² over rotations (Kabsch).
Mat3 Kabsch(const std::vector<Eigen::Vector3d>& a,
            const std::vector<Eigen::Vector3d>& b) {
  Mat3 m = Mat3::Zero();
  for (size_t i = 0; i < a.size(); ++i) m += b[i] * a[i].transpose();
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0
                                                                          : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace

BvhMotion ToBvhMotion(const SkeletonMotion& motion) {
  const Eigen::Index num_frames = motion.root_positions.rows();
  CHECK_GE(num_frames, 1);
  CHECK_EQ(motion.local_rotations.rows(), num_frames);
  const std::vector<std::vector<int>> children = Children();
  const RowMatrixXd& target = TargetOffsets();
  // World bone rotations W[t, c] as matrices, then the BVH world rotations.
  std::vector<std::array<Mat3, kNumJoints>> world(num_frames),
      joint(num_frames);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    double root[3] = {0, 0, 0}, positions[kPositionWidth], w[kQuatWidth];
    ForwardKinematicsFrame(
        root, motion.local_rotations.row(t).data(), positions, w);
    for (int c = 0; c < kNumJoints; ++c) {
      world[t][c] = motion::QuatToRotation<double>(Eigen::Vector4d(w + 4 * c));
    }
    for (int j = 0; j < kNumJoints; ++j) {
      if (children[j].empty()) {
        joint[t][j] = world[t][j];
      } else if (children[j].size() == 1) {
        joint[t][j] = world[t][children[j][0]];
      } else {
        std::vector<Eigen::Vector3d> rest, fitted;
        for (int c : children[j]) {
          const Eigen::Vector3d o = target.row(c).transpose();
          rest.push_back(o.normalized());
          fitted.push_back((world[t][c] * o).normalized());
        }
        joint[t][j] = Kabsch(rest, fitted);
      }
    }
  }
  BvhMotion bvh;
  bvh.offsets = target;
  for (int j : kBranchJoints) {
    for (int c : children[j]) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      const Eigen::Vector3d o = target.row(c).transpose();
      for (Eigen::Index t = 0; t < num_frames; ++t) {
        mean += joint[t][j].transpose() * (world[t][c] * o);
      }
      if (mean.norm() > 0.0)
        bvh.offsets.row(c) = (o.norm() / mean.norm()) * mean.transpose();
    }
  }
  bvh.root_positions = motion.root_positions;
  bvh.local_rotations.resize(num_frames, 9 * kNumJoints);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      const Mat3 local =
          j == 0
              ? joint[t][0]
              : Mat3(joint[t][motion::kParents[j]].transpose() * joint[t][j]);
      Eigen::Map<RowMat3>(bvh.local_rotations.row(t).data() + 9 * j) = local;
    }
  }
  return bvh;
}

RowMatrixXd BvhPositions(const BvhMotion& bvh) {
  const Eigen::Index num_frames = bvh.root_positions.rows();
  RowMatrixXd positions(num_frames, kPositionWidth);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    std::array<Mat3, kNumJoints> world;
    for (int j = 0; j < kNumJoints; ++j) {
      const Mat3 local =
          Eigen::Map<const RowMat3>(bvh.local_rotations.row(t).data() + 9 * j);
      if (j == 0) {
        world[0] = local;
        positions.row(t).segment<3>(0) = bvh.root_positions.row(t);
        continue;
      }
      const int p = motion::kParents[j];  // parents precede children
      world[j] = world[p] * local;
      positions.row(t).segment<3>(3 * j) =
          positions.row(t).segment<3>(3 * p) +
          (world[p] * bvh.offsets.row(j).transpose()).transpose();
    }
  }
  return positions;
}

void WriteFitBvh(const std::string& path,
                 const SkeletonMotion& motion,
                 const mocap::BvhWriteOptions& options) {
  const BvhMotion bvh = ToBvhMotion(motion);
  mocap::WriteHumanMl3dBvh(
      path, bvh.offsets, bvh.root_positions, bvh.local_rotations, options);
}

}  // namespace comand::ik
