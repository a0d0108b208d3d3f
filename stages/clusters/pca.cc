#include "stages/clusters/pca.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <glog/logging.h>

namespace comand::clusters {
namespace {

// Holds Eigen's products to one thread while alive: a multi-threaded GEMM
// picks its blocking from the thread count, which changes the bits.
class EigenSingleThread {
 public:
  EigenSingleThread() { Eigen::setNbThreads(1); }
  ~EigenSingleThread() { Eigen::setNbThreads(0); }  // 0: OpenMP's count again
  EigenSingleThread(const EigenSingleThread&) = delete;
  EigenSingleThread& operator=(const EigenSingleThread&) = delete;
};

constexpr int64_t kCovarianceChunk = 256;  // rows per rank update
constexpr int kMaxSubspaceSteps = 500;
constexpr double kResidualTolerance = 1e-7;  // relative to the top eigenvalue

std::vector<int64_t> FitRows(const std::vector<uint8_t>& fit, int64_t n) {
  std::vector<int64_t> rows;
  for (int64_t i = 0; i < n; ++i) {
    if (fit.empty() || fit[i]) rows.push_back(i);
  }
  return rows;
}

// The lower triangle of the covariance of rows `rows` of x around `mean`.
Eigen::MatrixXd Covariance(const RowMatrixXf& x,
                           const std::vector<int64_t>& rows,
                           const Eigen::RowVectorXd& mean) {
  const int64_t d = x.cols(), n = static_cast<int64_t>(rows.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(d, d);
  for (int64_t start = 0; start < n; start += kCovarianceChunk) {
    const int64_t len = std::min(kCovarianceChunk, n - start);
    Eigen::MatrixXd c(len, d);
    for (int64_t r = 0; r < len; ++r)
      c.row(r) = x.row(rows[start + r]).cast<double>() - mean;
    s.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
  }
  s /= std::max(1.0, n - 1.0);
  return s;
}

// p orthonormal columns spanning the columns of z (thin Householder Q).
Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& z) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
  return qr.householderQ() * Eigen::MatrixXd::Identity(z.rows(), z.cols());
}

// A fixed start block [d, p]: uniform entries in [-1, 1).
Eigen::MatrixXd StartBlock(int64_t d, int64_t p) {
  std::mt19937_64 rng(0x9e3779b97f4a7c15ULL);
  Eigen::MatrixXd q(d, p);
  for (int64_t j = 0; j < p; ++j) {
    for (int64_t i = 0; i < d; ++i)
      q(i, j) = static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0;
  }
  return q;
}

// The top m eigenpairs of the symmetric S (lower triangle) by subspace
// iteration with Rayleigh-Ritz steps.
void SubspaceEigen(const Eigen::MatrixXd& s, int m, PcaModel* model) {
  const int64_t d = s.rows(), p = std::min<int64_t>(d, 2 * m + 8);
  Eigen::MatrixXd q = Orthonormal(StartBlock(d, p));
  double worst = 0;
  for (int step = 1; step <= kMaxSubspaceSteps; ++step) {
    const Eigen::MatrixXd z = s.selfadjointView<Eigen::Lower>() * q;
    const Eigen::MatrixXd t = q.transpose() * z;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        0.5 * (t + t.transpose()));
    const Eigen::MatrixXd y =
        eig.eigenvectors().rightCols(m).rowwise().reverse();
    const Eigen::VectorXd theta = eig.eigenvalues().tail(m).reverse();
    const Eigen::MatrixXd u = q * y;
    // Residuals S u - theta u, with S u = S Q y = Z y.
    const Eigen::MatrixXd r = z * y - u * theta.asDiagonal();
    worst = r.colwise().norm().maxCoeff();
    model->iterations = step;
    if (worst <= kResidualTolerance * std::max(theta(0), 1e-300) ||
        step == kMaxSubspaceSteps) {
      model->basis = u;
      model->variance = theta;
      break;
    }
    q = Orthonormal(z);
  }
  if (worst > kResidualTolerance * std::max(model->variance(0), 1e-300)) {
    LOG(WARNING) << "pca: subspace iteration stopped after "
                 << kMaxSubspaceSteps << " steps, residual " << worst;
  }
}

}  // namespace

void FixEigenvectorSigns(Eigen::MatrixXd* vectors) {
  for (Eigen::Index j = 0; j < vectors->cols(); ++j) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < vectors->rows(); ++i) {
      if (std::abs((*vectors)(i, j)) > std::abs((*vectors)(best, j))) best = i;
    }
    if ((*vectors)(best, j) < 0) vectors->col(j) *= -1.0;
  }
}

PcaModel FitPca(const RowMatrixXf& x,
                const std::vector<uint8_t>& fit,
                int components) {
  const int64_t d = x.cols();
  CHECK(fit.empty() || static_cast<int64_t>(fit.size()) == x.rows());
  CHECK(components >= 1 && components <= d) << components << " of " << d;
  const std::vector<int64_t> rows = FitRows(fit, x.rows());
  CHECK_GE(rows.size(), 2u) << "pca: too few fit rows";
  const EigenSingleThread single_thread;
  PcaModel model;
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(d);
  for (int64_t i : rows) sum += x.row(i).cast<double>();
  model.mean = sum / static_cast<double>(rows.size());
  const Eigen::MatrixXd s = Covariance(x, rows, model.mean);
  if (d <= kPcaFullSolveMaxDims) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s);
    model.basis = eig.eigenvectors().rightCols(components).rowwise().reverse();
    model.variance = eig.eigenvalues().tail(components).reverse();
  } else {
    SubspaceEigen(s, components, &model);
  }
  FixEigenvectorSigns(&model.basis);
  return model;
}

RowMatrixXf ProjectPca(const RowMatrixXf& x, const PcaModel& model) {
  CHECK_EQ(x.cols(), model.basis.rows());
  const EigenSingleThread single_thread;
  RowMatrixXf out(x.rows(), model.basis.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::RowVectorXd c = x.row(i).cast<double>() - model.mean;
    out.row(i) = (c * model.basis).cast<float>();
  }
  return out;
}

}  // namespace comand::clusters
