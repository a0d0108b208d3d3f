#include "pipeline/core/motion/quaternion.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::ExpectMaxError;
using testing::LoadSampleF32;
using testing::MaxAbsDiff;

constexpr double kTol = 1e-6;  // golden README: d_quat functions

Quatf Row4(const RowMatrixXf& m, Eigen::Index i) {
  return m.row(i).transpose();
}
Eigen::Vector3f Row3(const RowMatrixXf& m, Eigen::Index i) {
  return m.row(i).transpose();
}
RowMatrixXf Flat(const Eigen::Matrix3f& m) {
  RowMatrixXf out(1, 9);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(0, 3 * i + j) = m(i, j);
  }
  return out;
}

class DQuat : public ::testing::Test {
 protected:
  RowMatrixXf q_ = LoadSampleF32("golden/d_quat/q.npy");
  RowMatrixXf r_ = LoadSampleF32("golden/d_quat/r.npy");
  RowMatrixXf v_ = LoadSampleF32("golden/d_quat/v.npy");
};

TEST_F(DQuat, QMul) {
  const RowMatrixXf golden = LoadSampleF32("golden/d_quat/qmul_q_r.npy");
  RowMatrixXf ours(golden.rows(), 4);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = QMul(Row4(q_, i), Row4(r_, i)).transpose();
  ExpectMaxError("d_qmul", MaxAbsDiff(ours, golden), kTol);
}

TEST_F(DQuat, QInv) {
  const RowMatrixXf golden = LoadSampleF32("golden/d_quat/qinv_q.npy");
  RowMatrixXf ours(golden.rows(), 4);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = QInv(Row4(q_, i)).transpose();
  ExpectMaxError("d_qinv", MaxAbsDiff(ours, golden), 0.0);
}

TEST_F(DQuat, QRot) {
  const RowMatrixXf golden = LoadSampleF32("golden/d_quat/qrot_q_v.npy");
  RowMatrixXf ours(golden.rows(), 3);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.block<1, 3>(i, 0) = QRot(Row4(q_, i), Row3(v_, i)).transpose();
  ExpectMaxError("d_qrot", MaxAbsDiff(ours, golden), kTol);
}

TEST_F(DQuat, QBetween) {
  const RowMatrixXf v0 = LoadSampleF32("golden/d_quat/qbetween_v0.npy");
  const RowMatrixXf v1 = LoadSampleF32("golden/d_quat/qbetween_v1.npy");
  const RowMatrixXf golden = LoadSampleF32("golden/d_quat/qbetween_v0_v1.npy");
  RowMatrixXf ours(golden.rows(), 4);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = QBetween(Row3(v0, i), Row3(v1, i)).transpose();
  ExpectMaxError("d_qbetween", MaxAbsDiff(ours, golden), kTol);
  // Worked examples of §4.
  EXPECT_NEAR(ours(1, 0), 0.7071068f, 1e-7);
  EXPECT_NEAR(ours(1, 2), -0.7071068f, 1e-7);
  EXPECT_NEAR(ours(2, 2), 0.7071068f, 1e-7);
  for (Eigen::Index i = 0; i < ours.rows(); ++i) EXPECT_GE(ours(i, 0), 0.0f);
}

TEST_F(DQuat, QuatToMatrix) {
  const RowMatrixXf golden =
      LoadSampleF32("golden/d_quat/quat_to_matrix_q.npy");
  ASSERT_EQ(golden.cols(), 9);
  RowMatrixXf ours(golden.rows(), 9);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = Flat(QuatToMatrix(Row4(q_, i)));
  ExpectMaxError("d_quat_to_matrix", MaxAbsDiff(ours, golden), kTol);
  // R·v = qrot(q, v).
  for (Eigen::Index i = 0; i < q_.rows(); ++i) {
    const Eigen::Vector3f a = QuatToMatrix(Row4(q_, i)) * Row3(v_, i);
    EXPECT_LT((a - QRot(Row4(q_, i), Row3(v_, i))).cwiseAbs().maxCoeff(), 1e-5);
  }
}

TEST_F(DQuat, QuatToCont6d) {
  const RowMatrixXf golden =
      LoadSampleF32("golden/d_quat/quat_to_cont6d_q.npy");
  RowMatrixXf ours(golden.rows(), 6);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = QuatToCont6d(Row4(q_, i)).transpose();
  ExpectMaxError("d_quat_to_cont6d", MaxAbsDiff(ours, golden), kTol);
  // +90° about Y: 6D = [0, 0, −1, 0, 1, 0] (§4).
  const Cont6df d = QuatToCont6d(Row4(q_, 2));
  EXPECT_NEAR(d[2], -1.0f, 1e-6);
  EXPECT_NEAR(d[4], 1.0f, 1e-6);
}

TEST_F(DQuat, Cont6dToMatrix) {
  const RowMatrixXf in = LoadSampleF32("golden/d_quat/cont6d_in.npy");
  const RowMatrixXf golden =
      LoadSampleF32("golden/d_quat/cont6d_to_matrix.npy");
  RowMatrixXf ours(golden.rows(), 9);
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    ours.row(i) = Flat(Cont6dToMatrix(in.row(i).transpose()));
  ExpectMaxError("d_cont6d_to_matrix", MaxAbsDiff(ours, golden), kTol);
}

TEST(Quaternion, CompositionAndInverse) {
  const Quatf a = QNormalize(Quatf(0.3f, -0.2f, 0.8f, 0.1f));
  const Quatf b = QNormalize(Quatf(-0.5f, 0.4f, 0.1f, 0.7f));
  const Eigen::Vector3f v(0.3f, -1.2f, 2.0f);
  EXPECT_LT((QRot(QMul(a, b), v) - QRot(a, QRot(b, v))).norm(), 1e-5);
  EXPECT_LT((QRot(QInv(a), QRot(a, v)) - v).norm(), 1e-5);
  EXPECT_LT((QMul(a, QInv(a)) - QIdentity()).norm(), 1e-6);
  // +30° about Y: (0.9659258, 0, 0.258819, 0) (§4).
  const Quatf y30 = QAboutY(static_cast<float>(M_PI / 6));
  EXPECT_NEAR(y30[0], 0.9659258f, 1e-7);
  EXPECT_NEAR(y30[2], 0.258819f, 1e-7);
}

TEST(QBetween, ParallelIsIdentityAntiparallelIsNaN) {
  // The "reference" variant has no guard (quirk Q6).
  const Quatf same =
      QBetween(Eigen::Vector3f(0, 0, 2), Eigen::Vector3f(0, 0, 5));
  EXPECT_LT((same - QIdentity()).norm(), 1e-7);
  const Quatf opposite =
      QBetween(Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, -1));
  EXPECT_TRUE(std::isnan(opposite[0]));
}

TEST(QBetweenSafe, FiniteWhereTheReferenceIsNaN) {
  const Eigen::Vector3f a(0.3f, -1.0f, 0.2f);
  const Quatf flip = QBetweenSafe(a, -2.0f * a);
  ASSERT_TRUE(flip.allFinite());
  EXPECT_NEAR(flip.norm(), 1.0f, 1e-6);
  EXPECT_LT((QRot(flip, a.normalized()) + a.normalized()).norm(), 1e-5);
  EXPECT_EQ(QBetweenSafe(Eigen::Vector3f::Zero(), a), QIdentity());
  const Eigen::Vector3f b(-0.5f, 0.1f, 0.9f);
  EXPECT_LT((QBetweenSafe(a, b) - QBetween(a, b)).norm(), 1e-7);
}

}  // namespace
}  // namespace comand::motion
