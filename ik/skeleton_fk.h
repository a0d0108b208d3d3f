#pragma once
// The HumanML3D target skeleton in double precision and its forward
// kinematics in the convention of the reference's quaternion IK
// (humanml3d-format.md §2–3, §6.7, §8.3).
//
// Convention ("bone rotations"): every joint c ≥ 1 carries a local rotation
// Q[c]; the world rotation of the bone that ends at c is
//   W[c] = W[rot_parent(c)] ⊗ Q[c],   W[0] = Q[0] (the root rotation r),
// and its position is P[c] = P[parent(c)] + W[c]·target_offset[c]. The
// rotation parent is the previous joint of c's kinematic chain, except that
// every chain restarts at the root rotation: the first bones of the chains
// (joints 1, 2, 3 and also 13, 14, whose chains start at spine3) are
// relative to r (quirk Q5). With the HumanML3D root r (the rotation turning
// the body's forward onto +Z) this is exactly recover_from_rot (§8.3).
//
// Quaternions are (w, x, y, z), real part first, as 4 consecutive scalars.
// Positions are metres, Y up. Header-only templates usable with ceres::Jet.

#include <array>

#include "pipeline/core/eigen_types.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::ik {

constexpr int kNumJoints = motion::kNumJoints;
constexpr int kPositionWidth = 3 * kNumJoints;  // 66: [T, 66] joint arrays
constexpr int kQuatWidth = 4 * kNumJoints;      // 88: [T, 88] rotations

// Rotation parent of each joint (see above); -1 for the root.
constexpr std::array<int, kNumJoints> kRotationParents = {
    -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 0, 12, 13, 14, 16, 17, 18, 19};

// Joints in an order where every parent and rotation parent comes first.
constexpr std::array<int, kNumJoints> kFkOrder = {
    0, 2,  5,  8,  11, 1,  4,  7,  10, 3,  6,
    9, 12, 15, 14, 17, 19, 21, 13, 16, 18, 20};

// Target offsets [22, 3] in double, from the float32 values of skeleton.h
// (row j = raw offset × bone length; row 0 is zero).
const RowMatrixXd& TargetOffsets();
// Target offset of `joint` as 3 doubles.
const double* TargetOffset(int joint);

// --- quaternion primitives on plain arrays (any scalar T, incl. Jets) ------

// out = q ⊗ r (Hamilton). out may not alias q or r.
template <typename T>
inline void QuatMul(const T* q, const T* r, T* out) {
  out[0] = q[0] * r[0] - q[1] * r[1] - q[2] * r[2] - q[3] * r[3];
  out[1] = q[0] * r[1] + q[1] * r[0] + q[2] * r[3] - q[3] * r[2];
  out[2] = q[0] * r[2] - q[1] * r[3] + q[2] * r[0] + q[3] * r[1];
  out[3] = q[0] * r[3] + q[1] * r[2] - q[2] * r[1] + q[3] * r[0];
}

// out = qrot(q, v) for a unit q: v + 2·(w·(u × v) + u × (u × v)).
// v is a double constant (a skeleton offset) or a T vector.
template <typename T, typename V>
inline void QuatRotate(const T* q, const V* v, T* out) {
  const T uv0 = q[2] * v[2] - q[3] * v[1];
  const T uv1 = q[3] * v[0] - q[1] * v[2];
  const T uv2 = q[1] * v[1] - q[2] * v[0];
  const T uuv0 = q[2] * uv2 - q[3] * uv1;
  const T uuv1 = q[3] * uv0 - q[1] * uv2;
  const T uuv2 = q[1] * uv1 - q[2] * uv0;
  out[0] = v[0] + 2.0 * (q[0] * uv0 + uuv0);
  out[1] = v[1] + 2.0 * (q[0] * uv1 + uuv1);
  out[2] = v[2] + 2.0 * (q[0] * uv2 + uuv2);
}

// Forward kinematics of one frame: root position [3], local rotations
// Q [88] (joint j at 4j..4j+3, joint 0 = r) → positions [66] and, when
// `world` is non-null, the world bone rotations W [88]. Rotations are
// expected to be unit quaternions.
template <typename T>
void ForwardKinematicsFrame(const T* root,
                            const T* local,
                            T* positions,
                            T* world = nullptr) {
  T w_buffer[kQuatWidth];
  T* w = world != nullptr ? world : w_buffer;
  for (int k = 0; k < 4; ++k) w[k] = local[k];
  for (int k = 0; k < 3; ++k) positions[k] = root[k];
  for (int n = 1; n < kNumJoints; ++n) {
    const int c = kFkOrder[n];
    QuatMul(w + 4 * kRotationParents[c], local + 4 * c, w + 4 * c);
    T bone[3];
    QuatRotate(w + 4 * c, TargetOffset(c), bone);
    const T* p = positions + 3 * motion::kParents[c];
    for (int k = 0; k < 3; ++k) positions[3 * c + k] = p[k] + bone[k];
  }
}

// FK of a whole motion: root [T, 3], local rotations [T, 88] → [T, 66].
RowMatrixXd ForwardKinematics(const RowMatrixXd& root_positions,
                              const RowMatrixXd& local_rotations);

// The continuous 6D (humanml3d-format.md §4: the first two columns of the
// rotation matrix, [R00, R10, R20, R01, R11, R21]) of every rotation of a
// [T, 88] array: [T, 132], joint j at columns 6j..6j+5. Joints 1..21 in the
// HumanML3D convention are the fit's own counterpart of feature dims 67–192.
RowMatrixXd RotationsToCont6d(const RowMatrixXd& rotations);

// Mean per-joint position error (m) between two [T, 66] arrays of equal
// shape: the mean over frames and the 22 joints of the Euclidean distance.
double Mpjpe(const RowMatrixXd& a, const RowMatrixXd& b);

// [T, 22] bone lengths (m) of a [T, 66] array; column 0 is 0.
RowMatrixXd BoneLengths(const RowMatrixXd& positions);

// Mean over frames 1..T−2 and joints of ‖P[t+1] − 2P[t] + P[t−1]‖ (m per
// frame²): the frame-to-frame jitter of a [T, 66] motion. 0 when T < 3.
double MeanAcceleration(const RowMatrixXd& positions);

}  // namespace comand::ik
