#include "pipeline/core/motion/quaternion.h"

#include <Eigen/Geometry>

namespace comand::motion {

Eigen::Matrix3f Cont6dToMatrix(const Cont6df& d) {
  const Eigen::Vector3f a(d[0], d[1], d[2]);
  const Eigen::Vector3f b(d[3], d[4], d[5]);
  // Divide component-wise (not by a reciprocal) as torch does.
  const float na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const Eigen::Vector3f x(a[0] / na, a[1] / na, a[2] / na);
  const Eigen::Vector3f z_raw = Cross(x, b);
  const float nz = std::sqrt(z_raw[0] * z_raw[0] + z_raw[1] * z_raw[1] +
                             z_raw[2] * z_raw[2]);
  const Eigen::Vector3f z(z_raw[0] / nz, z_raw[1] / nz, z_raw[2] / nz);
  const Eigen::Vector3f y = Cross(z, x);
  Eigen::Matrix3f m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = z;
  return m;
}

Quatf QBetweenSafe(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float aa = a.squaredNorm();
  const float bb = b.squaredNorm();
  if (!(aa > 0.0f) || !(bb > 0.0f)) return QIdentity();
  const Eigen::Vector3f v = Cross(a, b);
  const float w = std::sqrt(aa * bb) + a.dot(b);
  // Antiparallel: w and v vanish up to rounding (~1e-7 relative), so their
  // direction is noise; 1e-10 relative is an angle within ~1e-5 rad of 180°.
  if (w * w + v.squaredNorm() > 1e-10f * aa * bb) {
    return QNormalize(Quatf(w, v[0], v[1], v[2]));
  }
  // Cross a with the basis axis it is least aligned with.
  Eigen::Vector3f::Index axis = 0;
  a.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3f perpendicular =
      Cross(a, Eigen::Vector3f::Unit(axis)).normalized();
  return Quatf(0.0f, perpendicular[0], perpendicular[1], perpendicular[2]);
}

}  // namespace comand::motion
