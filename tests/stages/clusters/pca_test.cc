#include "stages/clusters/pca.h"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <omp.h>

namespace comand::clusters {
namespace {

// n rows of d dims with a decaying spectrum: x = z * diag(s) * R, z normal,
// s_j = 1 / (1 + j) (fixed seed).
RowMatrixXf Data(int64_t n, int64_t d, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd r(d, d);
  for (int64_t i = 0; i < d * d; ++i) r.data()[i] = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(r);
  const Eigen::MatrixXd rotation = qr.householderQ();
  Eigen::MatrixXd z(n, d);
  for (int64_t i = 0; i < n * d; ++i) z.data()[i] = normal(rng);
  for (int64_t j = 0; j < d; ++j) z.col(j) *= 1.0 / (1.0 + j);
  return (z * rotation).cast<float>() + RowMatrixXf::Constant(n, d, 3.0f);
}

// The reference: the full eigen-decomposition of the covariance.
Eigen::MatrixXd ReferenceBasis(const RowMatrixXf& x, int m) {
  const Eigen::MatrixXd xd = x.cast<double>();
  const Eigen::MatrixXd c = xd.rowwise() - xd.colwise().mean();
  const Eigen::MatrixXd cov = c.transpose() * c / (x.rows() - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  Eigen::MatrixXd basis = eig.eigenvectors().rightCols(m).rowwise().reverse();
  FixEigenvectorSigns(&basis);
  return basis;
}

void ExpectSameBasis(const Eigen::MatrixXd& a,
                     const Eigen::MatrixXd& b,
                     double tolerance) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    EXPECT_LT((a.col(j) - b.col(j)).norm(), tolerance) << "component " << j;
}

TEST(Pca, FullSolveMatchesTheReference) {
  const RowMatrixXf x = Data(400, 60, 1);
  const PcaModel m = FitPca(x, {}, 12);
  EXPECT_EQ(m.basis.cols(), 12);
  EXPECT_EQ(m.iterations, 0);
  ExpectSameBasis(m.basis, ReferenceBasis(x, 12), 1e-6);
  EXPECT_EQ(ProjectPca(x, m).cols(), 12);
  EXPECT_NEAR(ProjectPca(x, m).cast<double>().colwise().mean().norm(), 0, 1e-4);
}

TEST(Pca, SubspaceIterationMatchesTheReference) {
  const int64_t d = kPcaFullSolveMaxDims + 88;
  const RowMatrixXf x = Data(900, d, 2);
  const PcaModel m = FitPca(x, {}, 12);
  EXPECT_GT(m.iterations, 0);
  // Converged to residual 1e-7 of the top eigenvalue; the vectors then
  // agree to about residual / eigengap.
  ExpectSameBasis(m.basis, ReferenceBasis(x, 12), 1e-3);
  const Eigen::MatrixXd gram = m.basis.transpose() * m.basis;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(12, 12)).norm(), 1e-9);
  for (int j = 1; j < 12; ++j) EXPECT_GE(m.variance[j - 1], m.variance[j]);
}

TEST(Pca, FitsOnTheFitRowsOnly) {
  RowMatrixXf x = Data(200, 10, 3);
  std::vector<uint8_t> fit(200, 1);
  for (int i = 150; i < 200; ++i) {
    fit[i] = 0;
    x.row(i).setConstant(1000.0f);  // would dominate an unmasked fit
  }
  const PcaModel m = FitPca(x, fit, 3);
  ExpectSameBasis(m.basis, ReferenceBasis(x.topRows(150), 3), 1e-6);
  EXPECT_NEAR(m.mean[0], x.topRows(150).col(0).cast<double>().mean(), 1e-9);
}

TEST(Pca, LargestComponentOfEachVectorIsPositive) {
  Eigen::MatrixXd v(3, 2);
  v << 0.1, -0.2, -0.9, 0.1, 0.3, 0.9;
  FixEigenvectorSigns(&v);
  EXPECT_DOUBLE_EQ(v(1, 0), 0.9);
  EXPECT_DOUBLE_EQ(v(0, 0), -0.1);
  EXPECT_DOUBLE_EQ(v(2, 1), 0.9);
}

TEST(Pca, SameBitsTwiceAndForOneAndTwoThreads) {
  const RowMatrixXf x = Data(700, kPcaFullSolveMaxDims + 40, 4);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RowMatrixXf one = ProjectPca(x, FitPca(x, {}, 9));
  omp_set_num_threads(2);
  const RowMatrixXf two = ProjectPca(x, FitPca(x, {}, 9));
  const RowMatrixXf again = ProjectPca(x, FitPca(x, {}, 9));
  omp_set_num_threads(threads);
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(two == again);
}

}  // namespace
}  // namespace comand::clusters
