#include "ik/analytic_ik.h"

#include <cmath>

#include <glog/logging.h>

#include "pipeline/core/motion/gaussian_filter.h"

namespace comand::ik {
namespace {

constexpr double kHeadingSigma = 20.0;  // frames (§6.6)
constexpr double kHeadingTruncate = 4.0;

void Normalize4(double* q) {
  const double n =
      std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int k = 0; k < 4; ++k) q[k] /= n;
}

}  // namespace

void QuatBetween(const double* a, const double* b, double* q) {
  const double aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  if (!(aa > 0.0) || !(bb > 0.0)) {
    q[0] = 1.0;
    q[1] = q[2] = q[3] = 0.0;
    return;
  }
  q[0] = std::sqrt(aa * bb) + (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  q[1] = a[1] * b[2] - a[2] * b[1];
  q[2] = a[2] * b[0] - a[0] * b[2];
  q[3] = a[0] * b[1] - a[1] * b[0];
  // Antiparallel: w and u vanish up to rounding; 1e-24 relative is an angle
  // within ~1e-12 rad of 180°, where their direction is noise.
  if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-24 * aa * bb) {
    Normalize4(q);
    return;
  }
  // a × (the basis axis least aligned with a).
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(a[k]) < std::abs(a[axis])) axis = k;
  }
  double e[3] = {0.0, 0.0, 0.0};
  e[axis] = 1.0;
  q[0] = 0.0;
  q[1] = a[1] * e[2] - a[2] * e[1];
  q[2] = a[2] * e[0] - a[0] * e[2];
  q[3] = a[0] * e[1] - a[1] * e[0];
  Normalize4(q);
}

RowMatrixXd RootHeading(const RowMatrixXd& joints) {
  CHECK_EQ(joints.cols(), kPositionWidth);
  CHECK_GE(joints.rows(), 1);
  const Eigen::Index num_frames = joints.rows();
  // (0, 1, 0) × across = (across.z, 0, −across.x): only x and z are smoothed.
  RowMatrixXd forward_xz(num_frames, 2);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    const double* p = joints.row(t).data();
    double across[3];
    for (int k = 0; k < 3; ++k) {
      across[k] = (p[3 * motion::kLeftHip + k] - p[3 * motion::kRightHip + k]) +
                  (p[3 * motion::kRightShoulder + k] -
                   p[3 * motion::kLeftShoulder + k]);
    }
    const double n = std::sqrt(across[0] * across[0] + across[1] * across[1] +
                               across[2] * across[2]);
    forward_xz(t, 0) = across[2] / n;
    forward_xz(t, 1) = -across[0] / n;
  }
  forward_xz =
      motion::GaussianFilter1d(forward_xz, kHeadingSigma, kHeadingTruncate);
  RowMatrixXd r(num_frames, 4);
  const double target[3] = {0.0, 0.0, 1.0};
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    // qbetween normalises implicitly; a zero forward gives the identity.
    const double f[3] = {forward_xz(t, 0), 0.0, forward_xz(t, 1)};
    QuatBetween(f, target, r.row(t).data());
  }
  return r;
}

void AnalyticIkFrame(const double* joints,
                     const double* root_rotation,
                     double* local) {
  for (int k = 0; k < 4; ++k) local[k] = root_rotation[k];
  double world[kQuatWidth];
  for (int k = 0; k < 4; ++k) world[k] = root_rotation[k];
  for (const motion::Chain& chain : motion::kChains) {
    const double* parent_world = world;  // every chain starts from r
    for (int k = 1; k < chain.size; ++k) {
      const int c = chain.joints[k];
      const int p = chain.joints[k - 1];
      const double dir[3] = {joints[3 * c] - joints[3 * p],
                             joints[3 * c + 1] - joints[3 * p + 1],
                             joints[3 * c + 2] - joints[3 * p + 2]};
      const double rest[3] = {motion::kRawOffsets[c][0],
                              motion::kRawOffsets[c][1],
                              motion::kRawOffsets[c][2]};
      double swing[4];
      QuatBetween(rest, dir, swing);
      const double inv[4] = {parent_world[0],
                             -parent_world[1],
                             -parent_world[2],
                             -parent_world[3]};
      QuatMul(inv, swing, local + 4 * c);
      QuatMul(parent_world, local + 4 * c, world + 4 * c);
      parent_world = world + 4 * c;
    }
  }
}

SkeletonMotion AnalyticIk(const RowMatrixXd& joints) {
  CHECK_EQ(joints.cols(), kPositionWidth);
  const Eigen::Index num_frames = joints.rows();
  SkeletonMotion motion;
  motion.root_positions = joints.leftCols<3>();
  motion.local_rotations.resize(num_frames, kQuatWidth);
  const RowMatrixXd r = RootHeading(joints);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    double* q = motion.local_rotations.row(t).data();
    AnalyticIkFrame(joints.row(t).data(), r.row(t).data(), q);
    if (t == 0) continue;
    // Same hemisphere as the previous frame, joint by joint.
    const double* prev = motion.local_rotations.row(t - 1).data();
    for (int j = 0; j < kNumJoints; ++j) {
      double dot = 0.0;
      for (int k = 0; k < 4; ++k) dot += q[4 * j + k] * prev[4 * j + k];
      if (dot < 0.0) {
        for (int k = 0; k < 4; ++k) q[4 * j + k] = -q[4 * j + k];
      }
    }
  }
  return motion;
}

}  // namespace comand::ik
