#include "pipeline/core/motion/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/motion/feature_kernel.h"
#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/gaussian_filter.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::motion {
namespace {

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
constexpr int kWidth = 3 * kNumJoints;
constexpr double kHeadingSigma = 20.0;  // frames (§6.6)
constexpr double kHeadingTruncate = 4.0;

Vec3d JointD(const double* frame, int j) {
  return Vec3d(frame[3 * j], frame[3 * j + 1], frame[3 * j + 2]);
}
// v / ‖v‖ component-wise, as numpy divides (no reciprocal).
Vec3d NormalizeD(const Vec3d& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return Vec3d(v[0] / n, v[1] / n, v[2] / n);
}

void CheckJoints(const RowMatrixXd& joints, const FeatureOptions& options) {
  options.Check();
  if (joints.cols() != kWidth) {
    throw InputError(options.source,
                     "joints",
                     "expected shape [T, 66] (22 joints × xyz), got [" +
                         std::to_string(joints.rows()) + ", " +
                         std::to_string(joints.cols()) + "]");
  }
  if (joints.rows() < 2) {
    throw InputError(
        options.source,
        "joints",
        "expected at least 2 frames (features need frame t+1), got " +
            std::to_string(joints.rows()));
  }
  for (Eigen::Index t = 0; t < joints.rows(); ++t) {
    for (int c = 0; c < kWidth; ++c) {
      if (!std::isfinite(joints(t, c))) {
        std::ostringstream msg;
        msg << "expected finite positions, got " << joints(t, c) << " at frame "
            << t << ", joint " << c / 3 << " (" << kJointNames[c / 3]
            << "), axis "
            << "xyz"[c % 3];
        throw InputError(options.source, "joints", msg.str());
      }
    }
  }
}

// Rotation turning frame 0 to face +Z (§6.4), from the floored frame 0 in
// float64; the quaternion itself is float32 like the reference's qbetween.
Quatf FacingRotation(const double* frame0) {
  const Vec3d across = NormalizeD(
      (JointD(frame0, kFaceJoints[0]) - JointD(frame0, kFaceJoints[1])) +
      (JointD(frame0, kFaceJoints[2]) - JointD(frame0, kFaceJoints[3])));
  // (0, 1, 0) × across.
  const Vec3d forward = NormalizeD(Vec3d(across[2], 0.0, -across[0]));
  return QBetween(forward.cast<float>(), Vec3f(0.0f, 0.0f, 1.0f));
}

// Smoothed root heading r[t] (§6.6) from G (SoA [T, 66]) as SoA [T, 4]
// (w, x, y, z columns). The across vector uses (left hip − right hip) +
// (right shoulder − left shoulder) (quirk Q1) in float32; the smoothing and
// renormalisation run in float64.
kernel::SoaMatrixXf RootHeading(const kernel::SoaMatrixXf& g,
                                RowMatrixXd* forward_out) {
  const Eigen::Index num_frames = g.rows();
  // (0, 1, 0) × across = (across.z, 0, −across.x): only x and z need smoothing.
  RowMatrixXd forward_xz(num_frames, 2);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    const lanes::Vec3<float> across = lanes::Normalize(
        lanes::Add(lanes::Sub(kernel::LoadJoint<float>(g, t, kLeftHip),
                              kernel::LoadJoint<float>(g, t, kRightHip)),
                   lanes::Sub(kernel::LoadJoint<float>(g, t, kRightShoulder),
                              kernel::LoadJoint<float>(g, t, kLeftShoulder))));
    forward_xz(t, 0) = across.z;
    forward_xz(t, 1) = -across.x;
  }
  forward_xz = GaussianFilter1d(forward_xz, kHeadingSigma, kHeadingTruncate);
  kernel::SoaMatrixXf r(num_frames, 4);
  const Vec3f target(0.0f, 0.0f, 1.0f);
  if (forward_out != nullptr) forward_out->resize(num_frames, 3);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    const Vec3d f = NormalizeD(Vec3d(forward_xz(t, 0), 0.0, forward_xz(t, 1)));
    if (forward_out != nullptr) forward_out->row(t) = f.transpose();
    r.row(t) = QBetween(f.cast<float>(), target).transpose();
  }
  // Quirk Q2: the reference overwrites frame 0 with the identity.
  r.row(0) = QIdentity().transpose();
  return r;
}

// Feature rows from `begin` on, in whole blocks of Lanes<S>::kSize frames
// (S = float reaches every row; Array4f stops before a partial block), plus
// Q and L of those frames when `extras` is set. Returns the first row left.
template <typename S>
Eigen::Index FeatureRows(const kernel::SoaMatrixXf& g,
                         const kernel::SoaMatrixXf& r,
                         double foot_threshold,
                         FeatureExtras* extras,
                         Eigen::Index begin,
                         RowMatrixXf* features) {
  constexpr int kSize = kernel::Lanes<S>::kSize;
  kernel::FramePose<S> pose;
  Eigen::Index t = begin;
  for (; t + kSize <= features->rows(); t += kSize) {
    kernel::ComputePose<S>(g, r, t, &pose);
    kernel::StoreFeatureRows<S>(
        pose, g, r, t, foot_threshold, features->row(t).data());
    if (extras != nullptr) {
      kernel::StorePose<S>(pose,
                           extras->quaternions.row(t).data(),
                           extras->local_positions.row(t).data());
    }
  }
  return t;
}

// The canonical frame of §6.2–6.4, in place on the retargeted N [T, 66]:
// floor at y = 0, frame-0 root at the XZ origin, then G = qrot(q0, N) with
// q0 turning frame 0 to face +Z. G is float32, column-wise (SoA) for the
// lane kernels.
struct Canonical {
  kernel::SoaMatrixXf g;  // [T, 66] f32, column-major
  double floor_height;    // m
  Quatf facing;           // q0
};
Canonical Canonicalise(RowMatrixXd* n) {
  const Eigen::Index num_frames = n->rows();
  Canonical out;
  out.floor_height = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      out.floor_height = std::min(out.floor_height, (*n)(t, 3 * j + 1));
    }
  }
  const double origin_x = (*n)(0, 0);
  const double origin_z = (*n)(0, 2);
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    double* f = n->data() + t * kWidth;
    for (int j = 0; j < kNumJoints; ++j) {
      f[3 * j] -= origin_x;
      f[3 * j + 1] -= out.floor_height;
      f[3 * j + 2] -= origin_z;
    }
  }
  out.facing = FacingRotation(n->data());
  const lanes::Quat<float> q0 = ToLanes(out.facing);
  out.g.resize(num_frames, kWidth);
  Eigen::Index t = 0;
  for (; t + 4 <= num_frames; t += 4) {
    kernel::CanonicalFrames<Eigen::Array4f>(n->data(), q0, t, &out.g);
  }
  for (; t < num_frames; ++t) {
    kernel::CanonicalFrames<float>(n->data(), q0, t, &out.g);
  }
  return out;
}

}  // namespace

void FeatureOptions::Check() const {
  if (!(std::isfinite(foot_threshold) && foot_threshold > 0.0)) {
    throw InputError(
        source,
        "foot_threshold",
        "must be finite and > 0, got " + std::to_string(foot_threshold));
  }
}

RowMatrixXd RetargetToUniformSkeleton(const RowMatrixXd& joints, float* scale) {
  CHECK_EQ(joints.cols(), kWidth);
  CHECK_GE(joints.rows(), 1);
  const double* p0 = joints.data();
  // The reference stores source lengths in a float32 tensor and divides in
  // float32; the ratio then scales the float64 root.
  const float ls5 = static_cast<float>(
      (JointD(p0, kRightKnee) - JointD(p0, kRightHip)).norm());
  const float ls8 = static_cast<float>(
      (JointD(p0, kRightAnkle) - JointD(p0, kRightKnee)).norm());
  const float s =
      (kTargetBoneLengths[kRightKnee] + kTargetBoneLengths[kRightAnkle]) /
      (ls5 + ls8);
  if (scale != nullptr) *scale = s;
  RowMatrixXd n(joints.rows(), kWidth);
  for (Eigen::Index t = 0; t < joints.rows(); ++t) {
    const double* p = joints.data() + t * kWidth;
    double* out = n.data() + t * kWidth;
    for (int a = 0; a < 3; ++a) out[a] = static_cast<double>(s) * p[a];
    for (const Chain& chain : kChains) {
      for (int k = 1; k < chain.size; ++k) {
        const int c = chain.joints[k];
        const int par = chain.joints[k - 1];
        // Lt · d / ‖d‖ with one division per bone; the float32 quaternion
        // IK + FK of the reference is only accurate to ~1e-7 anyway.
        const Vec3d d = JointD(p, c) - JointD(p, par);
        const Vec3d bone =
            (static_cast<double>(kTargetBoneLengths[c]) / d.norm()) * d;
        for (int a = 0; a < 3; ++a) out[3 * c + a] = out[3 * par + a] + bone[a];
      }
    }
  }
  return n;
}

RowMatrixXf ExtractFeatures(const RowMatrixXd& joints,
                            const FeatureOptions& options,
                            FeatureExtras* extras) {
  CheckJoints(joints, options);
  const Eigen::Index num_frames = joints.rows();
  float scale = 0.0f;
  RowMatrixXd n = RetargetToUniformSkeleton(joints, &scale);
  if (extras != nullptr) extras->uniform_skeleton = n;
  const Canonical canonical = Canonicalise(&n);
  const kernel::SoaMatrixXf& g = canonical.g;
  const kernel::SoaMatrixXf r =
      RootHeading(g, extras != nullptr ? &extras->forward_smoothed : nullptr);

  RowMatrixXf features(num_frames - 1, kFeatureDim);
  if (extras != nullptr) {
    extras->local_positions.resize(num_frames, kWidth);
    extras->quaternions.resize(num_frames, 4 * kNumJoints);
  }
  const Eigen::Index rest = FeatureRows<Eigen::Array4f>(
      g, r, options.foot_threshold, extras, 0, &features);
  FeatureRows<float>(g, r, options.foot_threshold, extras, rest, &features);
  if (extras != nullptr) {
    // The last frame has Q and L but no feature row.
    kernel::FramePose<float> pose;
    kernel::ComputePose<float>(g, r, num_frames - 1, &pose);
    kernel::StorePose<float>(
        pose,
        extras->quaternions.row(num_frames - 1).data(),
        extras->local_positions.row(num_frames - 1).data());
    extras->global_positions = g;
    extras->scale = scale;
    extras->floor_height = canonical.floor_height;
    extras->facing = canonical.facing;
  }
  return features;
}

}  // namespace comand::motion
