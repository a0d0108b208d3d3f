#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "eval/metrics.h"
#include "pipeline/core/error.h"
#include "tests/eval/eval_test_util.h"

namespace comand::eval {
namespace {

using testing::RandomNormal;

// n samples whose sample mean is exactly 0 and sample covariance exactly I
// (up to rounding): centred normal draws whitened by their own Cholesky.
RowMatrix<double> WhiteSamples(int64_t n, int64_t d, uint32_t seed) {
  RowMatrix<double> z = RandomNormal<double>(n, d, seed);
  z.rowwise() -= z.colwise().mean();
  const Eigen::MatrixXd cov = (z.transpose() * z) / static_cast<double>(n - 1);
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  // z L^{-T}: solve L y^T = z^T.
  const Eigen::MatrixXd y =
      llt.matrixL().solve(Eigen::MatrixXd(z.transpose())).transpose();
  return y;
}

Gaussian MakeGaussian(const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov) {
  Gaussian g;
  g.mean = mean;
  g.cov = cov;
  g.n = 100;
  return g;
}

TEST(Fid, SetWithItselfIsZero) {
  const RowMatrix<float> x = RandomNormal<float>(4384, 64, 1, 3.0);
  FidDetails details;
  const double fid = Fid(x, x, &details, 1);
  EXPECT_NEAR(fid, 0.0, 1e-9 * details.trace_gt);
  EXPECT_TRUE(details.cholesky);
  EXPECT_FALSE(details.epsilon_retry);
}

// Diagonal covariances commute: FID = |mu1 - mu2|^2 + sum (a_i - b_i)^2 for
// standard deviations a and b, here through FitGaussian on samples whose
// sample statistics are exact.
TEST(Fid, ClosedFormForDiagonalGaussians) {
  const int64_t n = 3000, d = 6;
  const Eigen::VectorXd a =
      (Eigen::VectorXd(d) << 1, 2, 0.5, 3, 1, 0.1).finished();
  const Eigen::VectorXd b =
      (Eigen::VectorXd(d) << 2, 2, 1.5, 1, 0.2, 0.1).finished();
  const Eigen::RowVectorXd mu1 = Eigen::RowVectorXd::LinSpaced(d, 0, 1);
  const Eigen::RowVectorXd mu2 = Eigen::RowVectorXd::Constant(d, 0.3);
  RowMatrix<double> x1 = WhiteSamples(n, d, 2) * a.asDiagonal();
  RowMatrix<double> x2 = WhiteSamples(n, d, 3) * b.asDiagonal();
  x1.rowwise() += mu1;
  x2.rowwise() += mu2;
  const double expected = (mu1 - mu2).squaredNorm() + (a - b).squaredNorm();
  EXPECT_NEAR(Fid(x1, x2), expected, 1e-10 * expected);
}

// Non-commuting 2 x 2: S1 S2 has eigenvalues p, q >= 0, so
// tr (S1 S2)^(1/2) = sqrt(p) + sqrt(q) = sqrt(tr(S1 S2) + 2 sqrt(det S1 det
// S2)).
TEST(Fid, TwoByTwoClosedForm) {
  Eigen::MatrixXd s1(2, 2), s2(2, 2);
  s1 << 2, 0.5, 0.5, 1;
  s2 << 1, -0.3, -0.3, 0.5;
  const double tr_root = std::sqrt(
      (s1 * s2).trace() + 2 * std::sqrt(s1.determinant() * s2.determinant()));
  FidDetails details;
  EXPECT_NEAR(TraceSqrtProduct(s1, s2, &details), tr_root, 1e-14);
  const Eigen::Vector2d mu1(1, 2), mu2(0.5, 2.5);
  const double fid =
      FrechetDistance(MakeGaussian(mu1, s1), MakeGaussian(mu2, s2));
  EXPECT_NEAR(fid, 0.5 + 3 + 1.5 - 2 * tr_root, 1e-14);
}

// Against an independent route (Eigen's solver, A = S1^(1/2) explicitly).
TEST(Fid, MatchesExplicitSymmetricRoot) {
  const int d = 40;
  const Eigen::MatrixXd r1 = RandomNormal<double>(d, d, 4);
  const Eigen::MatrixXd r2 = RandomNormal<double>(d, d, 5);
  const Eigen::MatrixXd s1 = r1 * r1.transpose() / d;
  const Eigen::MatrixXd s2 =
      r2 * r2.transpose() / d + 0.1 * Eigen::MatrixXd::Identity(d, d);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e1(s1);
  const Eigen::MatrixXd a = e1.operatorSqrt();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e2(a * s2 * a);
  const double expected = e2.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  EXPECT_NEAR(TraceSqrtProduct(s1, s2), expected, 1e-12 * expected);
  EXPECT_NEAR(TraceSqrtProduct(s2, s1), expected, 1e-12 * expected);
}

// N <= D: singular covariances, Cholesky fails and the eigendecomposition
// route takes over.
TEST(Fid, SingularCovariancesUseTheEigenRoute) {
  const RowMatrix<float> x = RandomNormal<float>(30, 64, 6);
  const RowMatrix<float> y = RandomNormal<float>(30, 64, 7);
  FidDetails details;
  const double fid = Fid(x, x, &details);
  EXPECT_FALSE(details.cholesky);
  EXPECT_NEAR(fid, 0.0, 1e-5 * details.trace_gt);
  EXPECT_TRUE(std::isfinite(Fid(x, y)));
}

TEST(Fid, ClipsRoundingNegativesAndRejectsLargeOnes) {
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd tiny = eye;
  tiny(0, 0) = -1e-12;  // root 1e-6 i: below the 1e-3 tolerance
  FidDetails details;
  EXPECT_NEAR(TraceSqrtProduct(eye, tiny, &details), 1.0, 1e-15);
  EXPECT_EQ(details.negative_eigenvalues, 1);
  Eigen::MatrixXd bad = eye;
  bad(0, 0) = -1.0;  // root i: rejected as the reference rejects it
  EXPECT_THROW(TraceSqrtProduct(eye, bad), InputError);
}

TEST(Fid, NonFiniteTriggersTheEpsilonRetry) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(3, 3);
  s(1, 1) = std::numeric_limits<double>::infinity();
  FidDetails details;
  const double tr =
      TraceSqrtProduct(Eigen::MatrixXd::Identity(3, 3), s, &details);
  EXPECT_TRUE(details.epsilon_retry);
  EXPECT_FALSE(std::isfinite(tr));  // no second check, like the reference
}

TEST(Fid, SameForOneAndTwoThreads) {
  const RowMatrix<float> x = RandomNormal<float>(2000, 128, 8);
  const RowMatrix<float> y = RandomNormal<float>(1500, 128, 9, 1.2);
  const Gaussian g1 = FitGaussian(x, 1), g2 = FitGaussian(x, 2);
  EXPECT_EQ(g1.mean, g2.mean);
  EXPECT_EQ(g1.cov, g2.cov);
  EXPECT_EQ(Fid(x, y, nullptr, 1), Fid(x, y, nullptr, 2));
}

TEST(Fid, FloatMeanIsNumpysFloat32Mean) {
  const RowMatrix<float> x = RandomNormal<float>(1000, 5, 10, 4.0);
  Eigen::VectorXf sum = Eigen::VectorXf::Zero(5);
  for (int i = 0; i < 1000; ++i) sum += x.row(i).transpose();
  const Gaussian g = FitGaussian(x);
  EXPECT_TRUE(g.single_precision_mean);
  EXPECT_EQ(g.mean, (sum / 1000.0f).cast<double>());
  EXPECT_EQ(g.cov.rows(), 5);
  EXPECT_EQ(g.cov, g.cov.transpose());
}

TEST(Fid, RejectsBadInput) {
  const RowMatrix<float> one = RandomNormal<float>(1, 4, 0);
  EXPECT_THROW(FitGaussian(one), InputError);
  RowMatrix<float> nan = RandomNormal<float>(10, 4, 0);
  nan(3, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(FitGaussian(nan), InputError);
  const RowMatrix<float> a = RandomNormal<float>(10, 4, 0);
  const RowMatrix<float> b = RandomNormal<float>(10, 5, 0);
  EXPECT_THROW(Fid(a, b), InputError);
}

}  // namespace
}  // namespace comand::eval
