#pragma once
// Internal to features.cc: the per-frame part of process_file
// (humanml3d-format.md §6.5, §6.7–6.12) as templates over a lane type S from
// lane_math.h. S = float handles one frame, S = Eigen::Array4f four
// consecutive frames with the same IEEE operations, so both give identical
// bits and the SIMD path needs no tolerance of its own.
//
// Inputs are in structure-of-arrays form (column-major [T, C] matrices):
// column c of G holds coordinate c % 3 of joint c / 3 for all frames, and
// the 4 columns of r hold the heading quaternions' w, x, y, z. A lane load
// at frame t then reads frames t..t+kSize−1 from one contiguous column.

#include <cstddef>

#include <Eigen/Core>

#include "pipeline/core/motion/feature_layout.h"
#include "pipeline/core/motion/lane_math.h"
#include "pipeline/core/motion/skeleton.h"

namespace comand::motion::kernel {

// Column-major [T, C]: column c is contiguous over the frames t.
using SoaMatrixXf = Eigen::MatrixXf;

template <typename S>
struct Lanes;

template <>
struct Lanes<float> {
  static constexpr int kSize = 1;
  static float Load(const float* p) { return *p; }
  // One value from a row-major float64 array, rounded to float32.
  static float Gather(const double* p, Eigen::Index) {
    return static_cast<float>(*p);
  }
  static void Store(float v, float* out, Eigen::Index) { *out = v; }
  static void StoreContiguous(float v, float* out) { *out = v; }
  // Contact test: the float32 squared displacement compared in float64 with
  // "<".
  static float Contact(float d2, double threshold) {
    return static_cast<double>(d2) < threshold ? 1.0f : 0.0f;
  }
};

template <>
struct Lanes<Eigen::Array4f> {
  using S = Eigen::Array4f;
  static constexpr int kSize = 4;
  static S Load(const float* p) { return Eigen::Map<const S>(p); }  // unaligned
  static S Gather(const double* p, Eigen::Index stride) {
    return S(static_cast<float>(p[0]),
             static_cast<float>(p[stride]),
             static_cast<float>(p[2 * stride]),
             static_cast<float>(p[3 * stride]));
  }
  static void Store(const S& v, float* out, Eigen::Index stride) {
    for (int k = 0; k < kSize; ++k) out[k * stride] = v[k];
  }
  static void StoreContiguous(const S& v, float* out) {
    Eigen::Map<S> dst(out);
    dst = v;
  }
  static S Contact(const S& d2, double threshold) {
    S c;
    for (int k = 0; k < kSize; ++k)
      c[k] = Lanes<float>::Contact(d2[k], threshold);
    return c;
  }
};

template <typename S>
EIGEN_ALWAYS_INLINE lanes::Vec3<S> LoadJoint(const SoaMatrixXf& g,
                                             Eigen::Index t,
                                             int j) {
  const Eigen::Index n = g.rows();
  const float* p = g.data() + 3 * j * n + t;
  return {Lanes<S>::Load(p), Lanes<S>::Load(p + n), Lanes<S>::Load(p + 2 * n)};
}

template <typename S>
EIGEN_ALWAYS_INLINE lanes::Quat<S> LoadQuat(const SoaMatrixXf& r,
                                            Eigen::Index t) {
  const Eigen::Index n = r.rows();
  const float* p = r.data() + t;
  return {Lanes<S>::Load(p),
          Lanes<S>::Load(p + n),
          Lanes<S>::Load(p + 2 * n),
          Lanes<S>::Load(p + 3 * n)};
}

// G for frames t..: qrot(facing, float32(N)) (§6.4), N row-major [T, 66] f64.
template <typename S>
void CanonicalFrames(const double* n,
                     const lanes::Quat<float>& facing,
                     Eigen::Index t,
                     SoaMatrixXf* g) {
  const lanes::Quat<S> q{S(facing.w), S(facing.x), S(facing.y), S(facing.z)};
  constexpr int kWidth = 3 * kNumJoints;
  const Eigen::Index rows = g->rows();
  for (int j = 0; j < kNumJoints; ++j) {
    const double* p = n + t * kWidth + 3 * j;
    const lanes::Vec3<S> v{Lanes<S>::Gather(p, kWidth),
                           Lanes<S>::Gather(p + 1, kWidth),
                           Lanes<S>::Gather(p + 2, kWidth)};
    const lanes::Vec3<S> out = lanes::QRot(q, v);
    float* col = g->data() + 3 * j * rows + t;
    Lanes<S>::StoreContiguous(out.x, col);
    Lanes<S>::StoreContiguous(out.y, col + rows);
    Lanes<S>::StoreContiguous(out.z, col + 2 * rows);
  }
}

// Everything about frames t.. that does not need frame t+1.
template <typename S>
struct FramePose {
  lanes::Vec3<S> g[kNumJoints];  // G
  lanes::Quat<S> r;              // root heading
  lanes::Quat<S> q[kNumJoints];  // Q: q[0] = r, q[j] joint rotations (§6.7)
  lanes::Vec3<S>
      l[kNumJoints];  // L: root-relative, in the heading frame (§6.10)
};

template <typename S>
void ComputePose(const SoaMatrixXf& g,
                 const SoaMatrixXf& r,
                 Eigen::Index t,
                 FramePose<S>* pose) {
  for (int j = 0; j < kNumJoints; ++j) pose->g[j] = LoadJoint<S>(g, t, j);
  pose->r = LoadQuat<S>(r, t);
  pose->q[0] = pose->r;
  // Swing-only qbetween of each bone against its raw offset, relative to the
  // previous bone of the chain; every chain starts from the root heading.
  for (const Chain& chain : kChains) {
    lanes::Quat<S> parent = pose->r;
    for (int k = 1; k < chain.size; ++k) {
      const int c = chain.joints[k];
      const lanes::Vec3<S> dir = lanes::Normalize(
          lanes::Sub(pose->g[c], pose->g[chain.joints[k - 1]]));
      const lanes::Vec3<S> rest{
          S(kRawOffsets[c][0]), S(kRawOffsets[c][1]), S(kRawOffsets[c][2])};
      const lanes::Quat<S> local =
          lanes::QMul(lanes::QInv(parent), lanes::QBetween(rest, dir));
      pose->q[c] = local;
      parent = lanes::QMul(parent, local);  // recomposed, as the reference does
    }
  }
  const S root_x = pose->g[0].x;
  const S root_z = pose->g[0].z;
  for (int j = 0; j < kNumJoints; ++j) {
    const lanes::Vec3<S>& p = pose->g[j];
    pose->l[j] = lanes::QRot(
        pose->r, lanes::Vec3<S>{S(p.x - root_x), p.y, S(p.z - root_z)});
  }
}

// Writes Q (row-major [T, 88] at q_out) and L ([T, 66] at l_out) of the lanes.
template <typename S>
void StorePose(const FramePose<S>& pose, float* q_out, float* l_out) {
  for (int j = 0; j < kNumJoints; ++j) {
    const lanes::Quat<S>& q = pose.q[j];
    Lanes<S>::Store(q.w, q_out + 4 * j, 4 * kNumJoints);
    Lanes<S>::Store(q.x, q_out + 4 * j + 1, 4 * kNumJoints);
    Lanes<S>::Store(q.y, q_out + 4 * j + 2, 4 * kNumJoints);
    Lanes<S>::Store(q.z, q_out + 4 * j + 3, 4 * kNumJoints);
    Lanes<S>::Store(pose.l[j].x, l_out + 3 * j, 3 * kNumJoints);
    Lanes<S>::Store(pose.l[j].y, l_out + 3 * j + 1, 3 * kNumJoints);
    Lanes<S>::Store(pose.l[j].z, l_out + 3 * j + 2, 3 * kNumJoints);
  }
}

template <typename S>
EIGEN_ALWAYS_INLINE void Store3(const lanes::Vec3<S>& v, float* out) {
  Lanes<S>::Store(v.x, out, kFeatureDim);
  Lanes<S>::Store(v.y, out + 1, kFeatureDim);
  Lanes<S>::Store(v.z, out + 2, kFeatureDim);
}

// Feature rows t.. (row-major, 263 wide, starting at `out`) from the pose of
// frames t.. and G, r of frames t+1.. (§6.5, §6.8–6.12).
template <typename S>
void StoreFeatureRows(const FramePose<S>& pose,
                      const SoaMatrixXf& g,
                      const SoaMatrixXf& r,
                      Eigen::Index t,
                      double foot_threshold,
                      float* out) {
  constexpr Eigen::Index kStride = kFeatureDim;
  const lanes::Quat<S> r1 = LoadQuat<S>(r, t + 1);
  // Root rotation velocity: asin(dq.y), the sign of dq.w ignored (quirk Q4).
  Lanes<S>::Store(lanes::Asin(lanes::QMul(r1, lanes::QInv(pose.r)).y),
                  out + kRootRotVelDim,
                  kStride);
  lanes::Vec3<S> g1[kNumJoints];
  for (int j = 0; j < kNumJoints; ++j) g1[j] = LoadJoint<S>(g, t + 1, j);
  // Root linear velocity in the heading of t+1; joint velocities use t.
  const lanes::Vec3<S> root_vel = lanes::QRot(r1, lanes::Sub(g1[0], pose.g[0]));
  Lanes<S>::Store(root_vel.x, out + kRootLinVelBegin, kStride);
  Lanes<S>::Store(root_vel.z, out + kRootLinVelBegin + 1, kStride);
  Lanes<S>::Store(pose.l[0].y, out + kRootYDim, kStride);
  for (int j = 1; j < kNumJoints; ++j) {
    Store3(pose.l[j], out + RicIndex(j));
    S d[6];
    lanes::QuatToCont6d(pose.q[j], d);
    for (int k = 0; k < 6; ++k)
      Lanes<S>::Store(d[k], out + Rot6dIndex(j) + k, kStride);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    Store3(lanes::QRot(pose.r, lanes::Sub(g1[j], pose.g[j])),
           out + LocalVelIndex(j));
  }
  for (int k = 0; k < 4; ++k) {
    const lanes::Vec3<S> d =
        lanes::Sub(g1[kContactJoints[k]], pose.g[kContactJoints[k]]);
    const S d2 = d.x * d.x + d.y * d.y + d.z * d.z;
    Lanes<S>::Store(Lanes<S>::Contact(d2, foot_threshold),
                    out + kContactBegin + k,
                    kStride);
  }
}

}  // namespace comand::motion::kernel
