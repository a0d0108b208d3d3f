#include "ik/skeleton_fk.h"

#include <cmath>

#include <glog/logging.h>

#include "pipeline/core/motion/rotation.h"

namespace comand::ik {

const RowMatrixXd& TargetOffsets() {
  static const RowMatrixXd offsets = [] {
    RowMatrixXd o(kNumJoints, 3);
    for (int j = 0; j < kNumJoints; ++j) {
      const std::array<float, 3> f = motion::TargetOffset(j);
      for (int k = 0; k < 3; ++k) o(j, k) = static_cast<double>(f[k]);
    }
    return o;
  }();
  return offsets;
}

const double* TargetOffset(int joint) {
  return TargetOffsets().data() + 3 * joint;
}

RowMatrixXd ForwardKinematics(const RowMatrixXd& root_positions,
                              const RowMatrixXd& local_rotations) {
  CHECK_EQ(root_positions.cols(), 3);
  CHECK_EQ(local_rotations.cols(), kQuatWidth);
  CHECK_EQ(root_positions.rows(), local_rotations.rows());
  RowMatrixXd positions(root_positions.rows(), kPositionWidth);
  for (Eigen::Index t = 0; t < positions.rows(); ++t) {
    ForwardKinematicsFrame(root_positions.row(t).data(),
                           local_rotations.row(t).data(),
                           positions.row(t).data());
  }
  return positions;
}

RowMatrixXd RotationsToCont6d(const RowMatrixXd& rotations) {
  CHECK_EQ(rotations.cols(), kQuatWidth);
  RowMatrixXd out(rotations.rows(), 6 * kNumJoints);
  for (Eigen::Index t = 0; t < rotations.rows(); ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      const Eigen::Vector4d q = rotations.row(t).segment<4>(4 * j).transpose();
      out.row(t).segment<6>(6 * j) =
          motion::QuatToCont6dT<double>(q).transpose();
    }
  }
  return out;
}

double Mpjpe(const RowMatrixXd& a, const RowMatrixXd& b) {
  CHECK_EQ(a.rows(), b.rows());
  CHECK_EQ(a.cols(), kPositionWidth);
  CHECK_EQ(b.cols(), kPositionWidth);
  double sum = 0.0;
  for (Eigen::Index t = 0; t < a.rows(); ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      sum += (a.row(t).segment<3>(3 * j) - b.row(t).segment<3>(3 * j)).norm();
    }
  }
  return a.rows() == 0 ? 0.0 : sum / (a.rows() * kNumJoints);
}

RowMatrixXd BoneLengths(const RowMatrixXd& positions) {
  CHECK_EQ(positions.cols(), kPositionWidth);
  RowMatrixXd lengths = RowMatrixXd::Zero(positions.rows(), kNumJoints);
  for (Eigen::Index t = 0; t < positions.rows(); ++t) {
    for (int j = 1; j < kNumJoints; ++j) {
      const int p = motion::kParents[j];
      lengths(t, j) = (positions.row(t).segment<3>(3 * j) -
                       positions.row(t).segment<3>(3 * p))
                          .norm();
    }
  }
  return lengths;
}

double MeanAcceleration(const RowMatrixXd& positions) {
  CHECK_EQ(positions.cols(), kPositionWidth);
  if (positions.rows() < 3) return 0.0;
  double sum = 0.0;
  for (Eigen::Index t = 1; t + 1 < positions.rows(); ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      sum += (positions.row(t + 1).segment<3>(3 * j) -
              2.0 * positions.row(t).segment<3>(3 * j) +
              positions.row(t - 1).segment<3>(3 * j))
                 .norm();
    }
  }
  return sum / ((positions.rows() - 2) * kNumJoints);
}

}  // namespace comand::ik
