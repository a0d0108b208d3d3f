#include "pipeline/core/motion/rotation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "pipeline/core/motion/quaternion.h"
#include "tests/pipeline/core/motion/golden_util.h"

namespace comand::motion {
namespace {

using testing::LoadSampleF32;

// q and −q are the same rotation.
template <typename T>
T QuatDistance(const Quat<T>& a, const Quat<T>& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(Rotation, FloatFormsAgreeWithReferenceForms) {
  const RowMatrixXf q = LoadSampleF32("golden/d_quat/q.npy");
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Quatf qi = q.row(i).transpose();
    EXPECT_LT(
        (QuatToRotation<float>(qi) - QuatToMatrix(qi)).cwiseAbs().maxCoeff(),
        1e-6)
        << i;
    EXPECT_LT(
        (QuatToCont6dT<float>(qi) - QuatToCont6d(qi)).cwiseAbs().maxCoeff(),
        1e-6)
        << i;
    const Cont6df d = QuatToCont6d(qi);
    EXPECT_LT(
        (Cont6dToRotation<float>(d) - Cont6dToMatrix(d)).cwiseAbs().maxCoeff(),
        1e-6)
        << i;
  }
}

TEST(Rotation, QuatMatrixCont6dRoundTripsInDouble) {
  const RowMatrixXf q = LoadSampleF32("golden/d_quat/q.npy");
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Quat<double> qi = q.row(i).transpose().cast<double>().normalized();
    const Mat3<double> m = QuatToRotation<double>(qi);
    EXPECT_LT((m * m.transpose() - Mat3<double>::Identity()).norm(), 1e-12);
    const Quat<double> back = RotationToQuat<double>(m);
    EXPECT_GE(back[0], 0.0);
    EXPECT_LT(QuatDistance<double>(back, qi), 1e-12)
        << "row " << i;  // row 4 is 180° (w = 0)
    EXPECT_LT(QuatDistance<double>(
                  Cont6dToQuat<double>(QuatToCont6dT<double>(qi)), qi),
              1e-12);
  }
}

TEST(Rotation, Cont6dToRotationOrthonormalisesRawInput) {
  const RowMatrixXf in = LoadSampleF32("golden/d_quat/cont6d_in.npy");
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    const Mat3<double> m =
        Cont6dToRotation<double>(in.row(i).transpose().cast<double>());
    EXPECT_LT((m * m.transpose() - Mat3<double>::Identity()).norm(), 1e-12);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
  }
}

TEST(Rotation, AxisAngleRoundTrip) {
  const Vec3<double> aa(0.3, -1.1, 0.4);
  const Quat<double> q = AxisAngleToQuat<double>(aa);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_LT((QuatToAxisAngle<double>(q) - aa).norm(), 1e-12);
  EXPECT_LT((QuatToAxisAngle<double>(-q) - aa).norm(), 1e-12);
  // +90° about Y.
  const Quat<double> y90 =
      AxisAngleToQuat<double>(Vec3<double>(0, M_PI / 2, 0));
  EXPECT_NEAR(y90[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(y90[2], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(AxisAngleToQuat<double>(Vec3<double>::Zero()),
            Quat<double>(1, 0, 0, 0));
}

TEST(Rotation, BatchFormsMatchSingleAndKeepRowMajorLayout) {
  const RowMatrixXf q = LoadSampleF32("golden/d_quat/q.npy");
  const RowMatrixXf d = QuatsToCont6d(q);
  ASSERT_EQ(d.rows(), 12);
  ASSERT_EQ(d.cols(), 6);
  EXPECT_EQ(d(0, 1), d.data()[1]);
  EXPECT_EQ(d(1, 0), d.data()[6]);
  const RowMatrixXf m = QuatsToMatrices(q);
  const Eigen::Matrix3f m5 = QuatToMatrix(q.row(5).transpose());
  EXPECT_EQ(m(5, 1), m5(0, 1));
  EXPECT_EQ(m(5, 3), m5(1, 0));
  const RowMatrixXf back = Cont6dToQuats(d);
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    EXPECT_LT(
        QuatDistance<float>(back.row(i).transpose(), q.row(i).transpose()),
        1e-5)
        << i;
  }
}

}  // namespace
}  // namespace comand::motion
