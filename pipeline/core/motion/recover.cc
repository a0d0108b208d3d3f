#include "pipeline/core/motion/recover.h"

#include <array>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/quaternion.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::motion {
namespace {

using Vec3f = Eigen::Vector3f;
constexpr int kWidth = 3 * kNumJoints;

void CheckFeatures(const RowMatrixXf& features, const std::string& source) {
  if (features.cols() != kFeatureDim) {
    throw InputError(source,
                     "features",
                     "expected shape [T, 263], got [" +
                         std::to_string(features.rows()) + ", " +
                         std::to_string(features.cols()) + "]");
  }
}

Quatf RotationAt(const RootTrajectory& root, Eigen::Index t) {
  return Quatf(root.rotations(t, 0),
               root.rotations(t, 1),
               root.rotations(t, 2),
               root.rotations(t, 3));
}

}  // namespace

RootTrajectory RecoverRootRotPos(const RowMatrixXf& features,
                                 const std::string& source) {
  CheckFeatures(features, source);
  const Eigen::Index n = features.rows();
  RootTrajectory root;
  root.rotations.resize(n, 4);
  root.positions.resize(n, 3);
  // torch's CPU cumsum keeps a float64 running sum and rounds each output.
  double angle_sum = 0.0;
  double x_sum = 0.0;
  double z_sum = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    if (t > 0) angle_sum += features(t - 1, kRootRotVelDim);
    const float a = static_cast<float>(angle_sum);
    const Quatf qr(std::cos(a), 0.0f, std::sin(a), 0.0f);
    root.rotations.row(t) = qr.transpose();
    if (t > 0) {
      const Vec3f d = QRot(QInv(qr),
                           Vec3f(features(t - 1, kRootLinVelBegin),
                                 0.0f,
                                 features(t - 1, kRootLinVelBegin + 1)));
      x_sum += d[0];
      z_sum += d[2];
    }
    root.positions(t, 0) = static_cast<float>(x_sum);
    root.positions(t, 1) = features(t, kRootYDim);
    root.positions(t, 2) = static_cast<float>(z_sum);
  }
  return root;
}

RowMatrixXf RecoverFromRic(const RowMatrixXf& features,
                           const std::string& source) {
  const RootTrajectory root = RecoverRootRotPos(features, source);
  const Eigen::Index n = features.rows();
  RowMatrixXf positions(n, kWidth);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Quatf inv = QInv(RotationAt(root, t));
    const float* f = features.data() + t * kFeatureDim;
    float* out = positions.data() + t * kWidth;
    const float root_x = root.positions(t, 0);
    const float root_z = root.positions(t, 2);
    out[0] = root_x;
    out[1] = root.positions(t, 1);
    out[2] = root_z;
    for (int j = 1; j < kNumJoints; ++j) {
      const float* p = f + RicIndex(j);
      const Vec3f v = QRot(inv, Vec3f(p[0], p[1], p[2]));
      out[3 * j] = v[0] + root_x;  // RIC y is already absolute
      out[3 * j + 1] = v[1];
      out[3 * j + 2] = v[2] + root_z;
    }
  }
  return positions;
}

RowMatrixXf RecoverFromRot(const RowMatrixXf& features,
                           const std::string& source) {
  const RootTrajectory root = RecoverRootRotPos(features, source);
  const Eigen::Index n = features.rows();
  std::array<Vec3f, kNumJoints> offsets;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::array<float, 3> o = TargetOffset(j);
    offsets[j] = Vec3f(o[0], o[1], o[2]);
  }
  RowMatrixXf positions(n, kWidth);
  for (Eigen::Index t = 0; t < n; ++t) {
    const float* f = features.data() + t * kFeatureDim;
    float* out = positions.data() + t * kWidth;
    // The reference feeds the root through 6D and Gram–Schmidt too.
    const Eigen::Matrix3f root_matrix =
        Cont6dToMatrix(QuatToCont6d(RotationAt(root, t)));
    for (int a = 0; a < 3; ++a) out[a] = root.positions(t, a);
    for (const Chain& chain : kChains) {
      Eigen::Matrix3f m = root_matrix;
      for (int k = 1; k < chain.size; ++k) {
        const int c = chain.joints[k];
        const int p = chain.joints[k - 1];
        m = (m * Cont6dToMatrix(Eigen::Map<const Cont6df>(f + Rot6dIndex(c))))
                .eval();
        const Vec3f pos =
            m * offsets[c] + Vec3f(out[3 * p], out[3 * p + 1], out[3 * p + 2]);
        for (int a = 0; a < 3; ++a) out[3 * c + a] = pos[a];
      }
    }
  }
  return positions;
}

}  // namespace comand::motion
