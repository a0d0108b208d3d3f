#include "pipeline/core/motion/rotation.h"

#include <glog/logging.h>

#include "pipeline/core/motion/quaternion.h"

namespace comand::motion {

RowMatrixXf QuatsToCont6d(const RowMatrixXf& quats) {
  CHECK_EQ(quats.cols(), 4);
  RowMatrixXf out(quats.rows(), 6);
  for (Eigen::Index n = 0; n < quats.rows(); ++n) {
    out.row(n) = QuatToCont6d(quats.row(n).transpose()).transpose();
  }
  return out;
}

RowMatrixXf Cont6dToQuats(const RowMatrixXf& cont6d) {
  CHECK_EQ(cont6d.cols(), 6);
  RowMatrixXf out(cont6d.rows(), 4);
  for (Eigen::Index n = 0; n < cont6d.rows(); ++n) {
    const Eigen::Matrix3f m = Cont6dToMatrix(cont6d.row(n).transpose());
    out.row(n) = RotationToQuat<float>(m).transpose();
  }
  return out;
}

RowMatrixXf QuatsToMatrices(const RowMatrixXf& quats) {
  CHECK_EQ(quats.cols(), 4);
  RowMatrixXf out(quats.rows(), 9);
  for (Eigen::Index n = 0; n < quats.rows(); ++n) {
    const Eigen::Matrix3f m = QuatToMatrix(quats.row(n).transpose());
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out(n, 3 * i + j) = m(i, j);
    }
  }
  return out;
}

}  // namespace comand::motion
