#pragma once
// Rotation conversions for any scalar type (float for the features, double
// for the IK): quaternion ↔ matrix ↔ continuous 6D ↔ axis-angle. Conventions
// are those of humanml3d-format.md §4 and quaternion.h: quaternions are
// (w, x, y, z) with the real part first, matrices are active (R·v rotates v),
// and the 6D is the first two matrix columns [R00, R10, R20, R01, R11, R21].
//
// quaternion.h holds the float32 "reference" forms that reproduce the
// dataset; these templates are the general forms. For T = float,
// QuatToRotation and Cont6dToRotation give the same values as
// QuatToMatrix and Cont6dToMatrix up to rounding order.
//
// Header-only: templates, and small enough to inline into IK cost functors.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pipeline/core/eigen_types.h"

namespace comand::motion {

template <typename T>
using Quat = Eigen::Matrix<T, 4, 1>;  // (w, x, y, z)
template <typename T>
using Cont6d = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// Active rotation matrix of q; q need not be unit (s = 2/‖q‖²).
template <typename T>
Mat3<T> QuatToRotation(const Quat<T>& q) {
  const T w = q[0], x = q[1], y = q[2], z = q[3];
  const T s = T(2) / (w * w + x * x + y * y + z * z);
  Mat3<T> m;
  m << T(1) - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w),  //
      s * (x * y + z * w), T(1) - s * (x * x + z * z), s * (y * z - x * w),   //
      s * (x * z - y * w), s * (y * z + x * w), T(1) - s * (x * x + y * y);
  return m;
}

// Unit quaternion of a rotation matrix (Shepperd's method: picks the largest
// of w², x², y², z² for stability), with w ≥ 0. R must be orthonormal.
template <typename T>
Quat<T> RotationToQuat(const Mat3<T>& m) {
  using std::sqrt;
  const T trace = m(0, 0) + m(1, 1) + m(2, 2);
  Quat<T> q;
  if (trace >= m(0, 0) && trace >= m(1, 1) && trace >= m(2, 2)) {
    const T r = sqrt(T(1) + trace);  // 2|w|
    const T s = T(0.5) / r;
    q << T(0.5) * r, (m(2, 1) - m(1, 2)) * s, (m(0, 2) - m(2, 0)) * s,
        (m(1, 0) - m(0, 1)) * s;
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    const T r = sqrt(T(1) + m(0, 0) - m(1, 1) - m(2, 2));  // 2|x|
    const T s = T(0.5) / r;
    q << (m(2, 1) - m(1, 2)) * s, T(0.5) * r, (m(0, 1) + m(1, 0)) * s,
        (m(0, 2) + m(2, 0)) * s;
  } else if (m(1, 1) >= m(2, 2)) {
    const T r = sqrt(T(1) - m(0, 0) + m(1, 1) - m(2, 2));  // 2|y|
    const T s = T(0.5) / r;
    q << (m(0, 2) - m(2, 0)) * s, (m(0, 1) + m(1, 0)) * s, T(0.5) * r,
        (m(1, 2) + m(2, 1)) * s;
  } else {
    const T r = sqrt(T(1) - m(0, 0) - m(1, 1) + m(2, 2));  // 2|z|
    const T s = T(0.5) / r;
    q << (m(1, 0) - m(0, 1)) * s, (m(0, 2) + m(2, 0)) * s,
        (m(1, 2) + m(2, 1)) * s, T(0.5) * r;
  }
  if (q[0] < T(0)) q = -q;
  return q;
}

// 6D of a rotation matrix: column 0 then column 1.
template <typename T>
Cont6d<T> RotationToCont6d(const Mat3<T>& m) {
  Cont6d<T> d;
  d << m(0, 0), m(1, 0), m(2, 0), m(0, 1), m(1, 1), m(2, 1);
  return d;
}

// Gram–Schmidt 6D → matrix: x = normalize(a), z = normalize(x × b),
// y = z × x, R = [x | y | z]. Degenerate input (a = 0, a ∥ b) gives NaN.
template <typename T>
Mat3<T> Cont6dToRotation(const Cont6d<T>& d) {
  const Vec3<T> x = d.template head<3>().normalized();
  const Vec3<T> z = x.cross(d.template tail<3>()).normalized();
  Mat3<T> m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

template <typename T>
Cont6d<T> QuatToCont6dT(const Quat<T>& q) {
  return RotationToCont6d<T>(QuatToRotation<T>(q));
}
template <typename T>
Quat<T> Cont6dToQuat(const Cont6d<T>& d) {
  return RotationToQuat<T>(Cont6dToRotation<T>(d));
}

// Axis-angle (unit axis × angle in rad, as Ceres uses) → unit quaternion.
template <typename T>
Quat<T> AxisAngleToQuat(const Vec3<T>& aa) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = aa.squaredNorm();
  Quat<T> q;
  if (theta2 > T(0)) {
    const T theta = sqrt(theta2);
    const T k = sin(T(0.5) * theta) / theta;
    q << cos(T(0.5) * theta), aa[0] * k, aa[1] * k, aa[2] * k;
  } else {
    // First-order expansion near zero keeps derivatives finite.
    q << T(1), T(0.5) * aa[0], T(0.5) * aa[1], T(0.5) * aa[2];
  }
  return q;
}

// Unit quaternion → axis-angle with angle in [0, π] (q and −q agree).
template <typename T>
Vec3<T> QuatToAxisAngle(const Quat<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  const Quat<T> q = q_in[0] < T(0) ? Quat<T>(-q_in) : q_in;
  const Vec3<T> u(q[1], q[2], q[3]);
  const T sin_half = sqrt(u.squaredNorm());
  if (sin_half > T(0)) {
    const T theta = T(2) * atan2(sin_half, q[0]);
    return u * (theta / sin_half);
  }
  return u * T(2);  // first order near the identity
}

// Row-wise batch forms: [N, 4] quaternions ↔ [N, 6] 6D ↔ [N, 9] row-major
// matrices (row n holds R(0,0), R(0,1), ..., R(2,2)). float32 in and out.
RowMatrixXf QuatsToCont6d(const RowMatrixXf& quats);
RowMatrixXf Cont6dToQuats(const RowMatrixXf& cont6d);
RowMatrixXf QuatsToMatrices(const RowMatrixXf& quats);

}  // namespace comand::motion
