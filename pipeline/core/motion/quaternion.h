#pragma once
// float32 quaternion, rotation-matrix and continuous-6D primitives exactly as
// the HumanML3D reference computes them (humanml3d-format.md §4).
//
// A quaternion is an Eigen::Vector4f holding (w, x, y, z), real part FIRST.
// This is not Eigen::Quaternionf, whose coeffs() are (x, y, z, w). All
// operations run in float32, like the reference's torch code, and evaluate
// their terms in the reference's order so that results land within a few ulp
// of it. Matrices are active: R·v = QRot(q, v). The formulas themselves live
// in lane_math.h, which the feature extraction also runs on 4 frames at once.

#include <cmath>

#include <Eigen/Core>

#include "pipeline/core/motion/lane_math.h"

namespace comand::motion {

using Quatf = Eigen::Vector4f;               // (w, x, y, z)
using Cont6df = Eigen::Matrix<float, 6, 1>;  // [R00, R10, R20, R01, R11, R21]

// The identity rotation (1, 0, 0, 0).
inline Quatf QIdentity() { return Quatf(1.0f, 0.0f, 0.0f, 0.0f); }

// Conversions to and from the lane structs that hold the one implementation
// of each formula (lane_math.h).
inline lanes::Quat<float> ToLanes(const Quatf& q) {
  return {q[0], q[1], q[2], q[3]};
}
inline lanes::Vec3<float> ToLanes(const Eigen::Vector3f& v) {
  return {v[0], v[1], v[2]};
}
inline Quatf FromLanes(const lanes::Quat<float>& q) {
  return Quatf(q.w, q.x, q.y, q.z);
}
inline Eigen::Vector3f FromLanes(const lanes::Vec3<float>& v) {
  return Eigen::Vector3f(v.x, v.y, v.z);
}

// a × b in float32, torch.cross's term order.
inline Eigen::Vector3f Cross(const Eigen::Vector3f& a,
                             const Eigen::Vector3f& b) {
  return FromLanes(lanes::Cross(ToLanes(a), ToLanes(b)));
}

// Hamilton product q ⊗ r, so QRot(QMul(q, r), v) = QRot(q, QRot(r, v)).
// Term order of the reference's outer-product formulation (terms = r_i q_j).
inline Quatf QMul(const Quatf& q, const Quatf& r) {
  return FromLanes(lanes::QMul(ToLanes(q), ToLanes(r)));
}

// Conjugate (w, −x, −y, −z). Not renormalised: the inverse only for unit q.
inline Quatf QInv(const Quatf& q) { return Quatf(q[0], -q[1], -q[2], -q[3]); }

// Rotates v by a unit quaternion: v + 2·(w·(u × v) + u × (u × v)), u = (x, y,
// z).
inline Eigen::Vector3f QRot(const Quatf& q, const Eigen::Vector3f& v) {
  return FromLanes(lanes::QRot(ToLanes(q), ToLanes(v)));
}

// q / ‖q‖. The zero quaternion gives NaN (no guard, as in the reference).
inline Quatf QNormalize(const Quatf& q) {
  return FromLanes(lanes::QNormalize(ToLanes(q)));
}

// Shortest-arc rotation taking direction a to direction b ("reference"
// variant). a and b need not be unit length: w = sqrt(‖a‖²‖b‖²) + a·b,
// u = a × b, q = normalize(w, u). Parallel inputs give the identity; exactly
// antiparallel (or zero) inputs give the zero vector and hence NaN, because
// the reference has no guard (quirk Q6) and the features must reproduce that.
// The result always has w ≥ 0.
inline Quatf QBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return FromLanes(lanes::QBetween(ToLanes(a), ToLanes(b)));
}

// Guarded shortest arc for new code (the IK), not for reproducing the
// dataset: equals QBetween except that a zero-length input gives the
// identity and (near-)antiparallel inputs give a 180° turn about an axis
// perpendicular to a, instead of NaN. Always a finite unit quaternion for
// finite input.
Quatf QBetweenSafe(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

// Rotation about +Y by `angle` rad: (cos θ/2, 0, sin θ/2, 0).
inline Quatf QAboutY(float angle) {
  return Quatf(std::cos(0.5f * angle), 0.0f, std::sin(0.5f * angle), 0.0f);
}

// Active rotation matrix of q (need not be unit: s = 2/‖q‖²), R·v = QRot(q, v).
inline Eigen::Matrix3f QuatToMatrix(const Quatf& q) {
  float m[9];
  lanes::QuatToMatrix(ToLanes(q), m);
  return Eigen::Map<const Eigen::Matrix<float, 3, 3, Eigen::RowMajor>>(m);
}

// Continuous 6D of q: the first two columns of QuatToMatrix(q), column 0
// then column 1, i.e. [R00, R10, R20, R01, R11, R21].
inline Cont6df QuatToCont6d(const Quatf& q) {
  Cont6df d;
  lanes::QuatToCont6d(ToLanes(q), d.data());
  return d;
}

// 6D → rotation matrix by Gram–Schmidt: x = normalize(a), z = normalize(x × b),
// y = z × x, R = [x | y | z] (columns), with a = d[0:3], b = d[3:6]. Accepts
// non-orthonormal input; degenerate input (a = 0 or a ∥ b) gives NaN.
Eigen::Matrix3f Cont6dToMatrix(const Cont6df& d);

}  // namespace comand::motion
