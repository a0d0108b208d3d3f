// The lane kernels (lane_math.h, feature_kernel.h) must give the same bits
// for Eigen::Array4f (4 frames per SSE op) as for float (one frame).

#include "pipeline/core/motion/feature_kernel.h"

#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/core/motion/features.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using Array4 = Eigen::Array4f;

bool SameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

TEST(LaneMath, Array4MatchesFloatBitForBit) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (int trial = 0; trial < 200; ++trial) {
    lanes::Vec3<Array4> a, b;
    lanes::Vec3<float> as[4], bs[4];
    for (int k = 0; k < 4; ++k) {
      as[k] = {normal(rng), normal(rng), normal(rng)};
      bs[k] = {normal(rng), normal(rng), normal(rng)};
      a.x[k] = as[k].x, a.y[k] = as[k].y, a.z[k] = as[k].z;
      b.x[k] = bs[k].x, b.y[k] = bs[k].y, b.z[k] = bs[k].z;
    }
    const lanes::Quat<Array4> q = lanes::QBetween(a, b);
    const lanes::Vec3<Array4> n = lanes::Normalize(a);
    const lanes::Vec3<Array4> rot =
        lanes::QRot(lanes::QMul(q, lanes::QInv(q)), b);
    Array4 d[6];
    lanes::QuatToCont6d(q, d);
    const Array4 s = lanes::Asin(q.y);
    for (int k = 0; k < 4; ++k) {
      const lanes::Quat<float> qs = lanes::QBetween(as[k], bs[k]);
      const lanes::Vec3<float> ns = lanes::Normalize(as[k]);
      const lanes::Vec3<float> rots =
          lanes::QRot(lanes::QMul(qs, lanes::QInv(qs)), bs[k]);
      float ds[6];
      lanes::QuatToCont6d(qs, ds);
      EXPECT_TRUE(SameBits(q.w[k], qs.w) && SameBits(q.x[k], qs.x) &&
                  SameBits(q.y[k], qs.y) && SameBits(q.z[k], qs.z))
          << "qbetween trial " << trial;
      EXPECT_TRUE(SameBits(n.x[k], ns.x) && SameBits(n.y[k], ns.y) &&
                  SameBits(n.z[k], ns.z))
          << "normalize";
      EXPECT_TRUE(SameBits(rot.x[k], rots.x) && SameBits(rot.y[k], rots.y) &&
                  SameBits(rot.z[k], rots.z))
          << "qrot";
      for (int i = 0; i < 6; ++i)
        EXPECT_TRUE(SameBits(d[i][k], ds[i])) << "cont6d " << i;
      EXPECT_TRUE(SameBits(s[k], lanes::Asin(qs.y))) << "asin";
    }
  }
}

TEST(FeatureKernel, FourFrameBlocksMatchSingleFrames) {
  const RowMatrixXd joints =
      testing::LoadSampleF32("new_joints/012314.npy").cast<double>();
  FeatureExtras extras;
  const RowMatrixXf features = ExtractFeatures(joints, {}, &extras);
  const kernel::SoaMatrixXf g = extras.global_positions;
  const kernel::SoaMatrixXf r = extras.quaternions.leftCols(4);
  RowMatrixXf scalar(features.rows(), features.cols());
  RowMatrixXf blocked(features.rows(), features.cols());
  for (Eigen::Index t = 0; t < scalar.rows(); ++t) {
    kernel::FramePose<float> pose;
    kernel::ComputePose<float>(g, r, t, &pose);
    kernel::StoreFeatureRows<float>(pose, g, r, t, 0.002, scalar.row(t).data());
  }
  Eigen::Index t = 0;
  for (; t + 4 <= blocked.rows(); t += 4) {
    kernel::FramePose<Array4> pose;
    kernel::ComputePose<Array4>(g, r, t, &pose);
    kernel::StoreFeatureRows<Array4>(
        pose, g, r, t, 0.002, blocked.row(t).data());
  }
  blocked.bottomRows(blocked.rows() - t) =
      scalar.bottomRows(blocked.rows() - t);
  EXPECT_EQ(
      std::memcmp(scalar.data(), blocked.data(), sizeof(float) * scalar.size()),
      0);
  EXPECT_EQ(std::memcmp(
                scalar.data(), features.data(), sizeof(float) * scalar.size()),
            0);
}

}  // namespace
}  // namespace comand::motion
