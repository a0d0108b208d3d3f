#pragma once
// The float32 quaternion formulas of humanml3d-format.md §4, written once
// for a "lane" type S: float (one value) or Eigen::Array4f (four independent
// values, e.g. four frames, one SSE instruction per operation). Every lane
// runs the same IEEE operations in the same order as the float version, so
// both give identical bits; quaternion.h's public functions are the float
// instantiation. Internal to comand_motion: callers use quaternion.h.

#include <cmath>

#include <Eigen/Core>

#ifdef __SSE__
#include <xmmintrin.h>
#endif

namespace comand::motion::lanes {

// The kernels call these per joint and frame; GCC would otherwise leave
// some of them out of line, passing 16-byte lanes through memory.

template <typename S>
struct Vec3 {
  S x, y, z;
};
template <typename S>
struct Quat {
  S w, x, y, z;  // real part first
};

// Correctly rounded sqrt per lane. Not Eigen's Array4f::sqrt(): with
// EIGEN_FAST_MATH (the default) its SSE packet sqrt is an rsqrt estimate plus
// one Newton step, which is off by 1–2 ulp.
inline float Sqrt(float v) { return std::sqrt(v); }
inline Eigen::Array4f Sqrt(const Eigen::Array4f& v) {
#ifdef __SSE__
  Eigen::Array4f out;
  _mm_storeu_ps(out.data(), _mm_sqrt_ps(_mm_loadu_ps(v.data())));
  return out;
#else
  return Eigen::Array4f(
      std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3]));
#endif
}

// asin per lane with the scalar libm asinf, so lanes match floats bit for bit.
inline float Asin(float v) { return std::asin(v); }
inline Eigen::Array4f Asin(const Eigen::Array4f& v) {
  return Eigen::Array4f(
      std::asin(v[0]), std::asin(v[1]), std::asin(v[2]), std::asin(v[3]));
}

template <typename S>
EIGEN_ALWAYS_INLINE Vec3<S> Sub(const Vec3<S>& a, const Vec3<S>& b) {
  return {S(a.x - b.x), S(a.y - b.y), S(a.z - b.z)};
}
template <typename S>
EIGEN_ALWAYS_INLINE Vec3<S> Add(const Vec3<S>& a, const Vec3<S>& b) {
  return {S(a.x + b.x), S(a.y + b.y), S(a.z + b.z)};
}

// a × b, torch.cross's term order.
template <typename S>
EIGEN_ALWAYS_INLINE Vec3<S> Cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {S(a.y * b.z - a.z * b.y),
          S(a.z * b.x - a.x * b.z),
          S(a.x * b.y - a.y * b.x)};
}

// v / ‖v‖, dividing each component (no reciprocal), as numpy and torch do.
template <typename S>
EIGEN_ALWAYS_INLINE Vec3<S> Normalize(const Vec3<S>& v) {
  const S n = Sqrt(S(v.x * v.x + v.y * v.y + v.z * v.z));
  return {S(v.x / n), S(v.y / n), S(v.z / n)};
}

// Hamilton product q ⊗ r in the reference's term order (terms = r_i q_j).
template <typename S>
EIGEN_ALWAYS_INLINE Quat<S> QMul(const Quat<S>& q, const Quat<S>& r) {
  return {S(r.w * q.w - r.x * q.x - r.y * q.y - r.z * q.z),
          S(r.w * q.x + r.x * q.w - r.y * q.z + r.z * q.y),
          S(r.w * q.y + r.x * q.z + r.y * q.w - r.z * q.x),
          S(r.w * q.z - r.x * q.y + r.y * q.x + r.z * q.w)};
}

template <typename S>
EIGEN_ALWAYS_INLINE Quat<S> QInv(const Quat<S>& q) {
  return {q.w, S(-q.x), S(-q.y), S(-q.z)};
}

// v + 2·(w·(u × v) + u × (u × v)).
template <typename S>
EIGEN_ALWAYS_INLINE Vec3<S> QRot(const Quat<S>& q, const Vec3<S>& v) {
  const Vec3<S> u{q.x, q.y, q.z};
  const Vec3<S> uv = Cross(u, v);
  const Vec3<S> uuv = Cross(u, uv);
  return {S(v.x + 2.0f * (q.w * uv.x + uuv.x)),
          S(v.y + 2.0f * (q.w * uv.y + uuv.y)),
          S(v.z + 2.0f * (q.w * uv.z + uuv.z))};
}

template <typename S>
EIGEN_ALWAYS_INLINE Quat<S> QNormalize(const Quat<S>& q) {
  const S n = Sqrt(S(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z));
  return {S(q.w / n), S(q.x / n), S(q.y / n), S(q.z / n)};
}

// Shortest arc a → b: normalize(sqrt(‖a‖²‖b‖²) + a·b, a × b); no NaN guard.
template <typename S>
EIGEN_ALWAYS_INLINE Quat<S> QBetween(const Vec3<S>& a, const Vec3<S>& b) {
  const Vec3<S> v = Cross(a, b);
  const S aa = a.x * a.x + a.y * a.y + a.z * a.z;
  const S bb = b.x * b.x + b.y * b.y + b.z * b.z;
  const S w = Sqrt(S(aa * bb)) + (a.x * b.x + a.y * b.y + a.z * b.z);
  return QNormalize(Quat<S>{w, v.x, v.y, v.z});
}

// Row-major 3×3 active matrix of q with s = 2/‖q‖².
template <typename S>
EIGEN_ALWAYS_INLINE void QuatToMatrix(const Quat<S>& q, S* m) {
  const S two_s = 2.0f / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  m[0] = 1.0f - two_s * (q.y * q.y + q.z * q.z);
  m[1] = two_s * (q.x * q.y - q.z * q.w);
  m[2] = two_s * (q.x * q.z + q.y * q.w);
  m[3] = two_s * (q.x * q.y + q.z * q.w);
  m[4] = 1.0f - two_s * (q.x * q.x + q.z * q.z);
  m[5] = two_s * (q.y * q.z - q.x * q.w);
  m[6] = two_s * (q.x * q.z - q.y * q.w);
  m[7] = two_s * (q.y * q.z + q.x * q.w);
  m[8] = 1.0f - two_s * (q.x * q.x + q.y * q.y);
}

// Continuous 6D: [R00, R10, R20, R01, R11, R21].
template <typename S>
EIGEN_ALWAYS_INLINE void QuatToCont6d(const Quat<S>& q, S* d) {
  S m[9];
  QuatToMatrix(q, m);
  d[0] = m[0];
  d[1] = m[3];
  d[2] = m[6];
  d[3] = m[1];
  d[4] = m[4];
  d[5] = m[7];
}

}  // namespace comand::motion::lanes
