// FID (evaluation.md §5.5): Gaussian fits with a symmetric rank-N update
// (OpenBLAS SYRK, the BLAS numpy uses here), and the trace of the product's
// principal square root from one Cholesky factorisation and one
// eigenvalues-only symmetric eigensolver (Eigen: the same code, hence the
// same bits, in every binary whatever LAPACK it links).

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <omp.h>

#include "eval/metrics.h"
#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"

extern "C" {
// OpenBLAS's CBLAS entry point (only libopenblas defines cblas_* in this
// project's binaries). The Fortran dsyrk_ would bind to whichever BLAS comes
// first in a binary: Ceres' link interface puts ATLAS's single-threaded
// libf77blas there in `comand`. Enum arguments as their int values.
void cblas_dsyrk(int order,
                 int uplo,
                 int trans,
                 int n,
                 int k,
                 double alpha,
                 const double* a,
                 int lda,
                 double beta,
                 double* c,
                 int ldc);
}
constexpr int kCblasColMajor = 102, kCblasNoTrans = 111, kCblasLower = 122;

namespace comand::eval {
namespace {

// OpenBLAS (OpenMP build) and Eigen's matrix products take their thread
// count from omp_get_max_threads() at each call; this scopes it to the
// caller's `threads`. Both split the output among threads, never a sum, so
// the bits do not depend on the count.
class BlasThreads {
 public:
  explicit BlasThreads(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs());
  }
  ~BlasThreads() { omp_set_num_threads(saved_); }
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;

 private:
  int saved_;
};

int AsInt(Eigen::Index v, const char* what) {
  if (v > 0x7fffffff) {
    throw InputError("eval", what, "size too large for BLAS");
  }
  return static_cast<int>(v);
}

// Eigenvalues of a symmetric PSD matrix similar to s1 * s2:
// M = L^T s2 L with s1 = L L^T, or M = G^T s2 G with G = V sqrt(W) from
// s1 = V W V^T when s1 is not positive definite. G^T s2 G has the eigenvalues
// of A s2 A, A = s1^(1/2) = G V^T (metrics_ref._trace_sqrt_eigh), because the
// two are similar through the orthogonal V. Ascending; NaN when the solver
// fails or the input is not finite.
Eigen::VectorXd SimilarEigenvalues(const Eigen::MatrixXd& s1,
                                   const Eigen::MatrixXd& s2,
                                   bool* cholesky) {
  const Eigen::Index n = s1.rows();
  const Eigen::VectorXd failed = Eigen::VectorXd::Constant(n, NAN);
  if (!s1.allFinite() || !s2.allFinite()) return failed;
  Eigen::MatrixXd m;
  const Eigen::LLT<Eigen::MatrixXd> llt(s1);
  *cholesky = llt.info() == Eigen::Success;
  if (*cholesky) {
    const Eigen::MatrixXd s2l = s2 * llt.matrixL();
    m.noalias() = llt.matrixU() * s2l;  // U = L^T
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> root(s1);
    if (root.info() != Eigen::Success) return failed;
    const Eigen::MatrixXd g =
        root.eigenvectors() *
        root.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    const Eigen::MatrixXd s2g = s2 * g;
    m.noalias() = g.transpose() * s2g;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      m, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return failed;
  return eig.eigenvalues();
}

}  // namespace

template <typename Scalar>
Gaussian FitGaussian(const RowMatrix<Scalar>& acts, int threads) {
  const Eigen::Index n = acts.rows(), d = acts.cols();
  if (n < 2 || d < 1) {
    throw InputError("eval",
                     "FitGaussian",
                     "needs an [N, D] array with N >= 2, got [" +
                         std::to_string(n) + ", " + std::to_string(d) + "]");
  }
  Gaussian g;
  g.n = n;
  // numpy's mean along axis 0 adds whole rows one after the other in the
  // array's dtype and divides in that dtype; these loops give its bits.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> sum =
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(d);
  Eigen::VectorXd sum_d = Eigen::VectorXd::Zero(d);
  for (Eigen::Index i = 0; i < n; ++i) {
    sum += acts.row(i).transpose();
    sum_d += acts.row(i).transpose().template cast<double>();
  }
  // A NaN or inf anywhere makes its column's double sum non-finite.
  if (!sum_d.allFinite()) {
    throw InputError("eval", "FitGaussian", "embeddings contain NaN or inf");
  }
  g.mean = (sum / static_cast<Scalar>(n)).template cast<double>();
  g.single_precision_mean = sizeof(Scalar) == sizeof(float);
  const Eigen::VectorXd mean_d = sum_d / static_cast<double>(n);
  // S = X^T X / (N - 1) for the centred rows X, as SYRK updates over a few
  // equal chunks of at most kCovChunk rows, in row order (the split depends
  // on N alone): a chunk of row-major centred rows is a column-major
  // D x rows matrix, so no transpose is needed. Chunks bound the double
  // copy; few of them keep the threads' barriers few (costly when the cores
  // are shared).
  constexpr Eigen::Index kCovChunk = 4096;
  const Eigen::Index num_chunks = (n + kCovChunk - 1) / kCovChunk;
  const Eigen::Index chunk_rows = (n + num_chunks - 1) / num_chunks;
  const int di = AsInt(d, "FitGaussian");
  std::vector<double> chunk(static_cast<size_t>(d * chunk_rows));
  g.cov.resize(d, d);
  {
    BlasThreads scope(threads);
    for (Eigen::Index lo = 0; lo < n; lo += chunk_rows) {
      const Eigen::Index rows = std::min(chunk_rows, n - lo);
      for (Eigen::Index i = 0; i < rows; ++i) {
        const Scalar* src = acts.data() + (lo + i) * d;
        double* dst = chunk.data() + i * d;
        for (Eigen::Index j = 0; j < d; ++j) {
          dst[j] = static_cast<double>(src[j]) - mean_d[j];
        }
      }
      cblas_dsyrk(kCblasColMajor,
                  kCblasLower,
                  kCblasNoTrans,
                  di,
                  AsInt(rows, "FitGaussian"),
                  1.0,
                  chunk.data(),
                  di,
                  lo == 0 ? 0.0 : 1.0,
                  g.cov.data(),
                  di);
    }
  }
  g.cov.triangularView<Eigen::StrictlyUpper>() = g.cov.transpose();
  g.cov /= static_cast<double>(n - 1);
  return g;
}

double TraceSqrtProduct(const Eigen::MatrixXd& s1,
                        const Eigen::MatrixXd& s2,
                        FidDetails* details,
                        int threads) {
  if (s1.rows() != s1.cols() || s2.rows() != s2.cols() ||
      s1.rows() != s2.rows() || s1.rows() < 1) {
    throw InputError(
        "eval", "TraceSqrtProduct", "covariances must be square of equal size");
  }
  FidDetails local;
  FidDetails* info = details != nullptr ? details : &local;
  BlasThreads scope(threads);
  Eigen::VectorXd lambda = SimilarEigenvalues(s1, s2, &info->cholesky);
  info->epsilon_retry = false;
  if (!lambda.allFinite()) {
    // Guard 1: add eps to both diagonals and retry once, unchecked.
    info->epsilon_retry = true;
    const Eigen::MatrixXd eye =
        Eigen::MatrixXd::Identity(s1.rows(), s1.cols()) * kFidEpsilon;
    lambda = SimilarEigenvalues(s1 + eye, s2 + eye, &info->cholesky);
  }
  info->min_eigenvalue = lambda.size() > 0 ? lambda.minCoeff() : 0.0;
  info->negative_eigenvalues = 0;
  double trace = 0.0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (lambda[k] < 0.0) {
      // Guard 2: the root of a negative eigenvalue is imaginary; the
      // reference keeps the real part (0 here) unless the imaginary part
      // exceeds kImagTolerance.
      ++info->negative_eigenvalues;
      if (std::sqrt(-lambda[k]) > kImagTolerance) {
        throw InputError("eval",
                         "TraceSqrtProduct",
                         "imaginary component " +
                             std::to_string(std::sqrt(-lambda[k])) +
                             " in the covariance product's square root "
                             "(covariances not positive semi-definite)");
      }
      continue;
    }
    trace += std::sqrt(lambda[k]);  // NaN propagates (no second check)
  }
  info->trace_sqrt = trace;
  return trace;
}

double FrechetDistance(const Gaussian& gt,
                       const Gaussian& gen,
                       FidDetails* details,
                       int threads) {
  if (gt.mean.size() != gen.mean.size() || gt.cov.rows() != gen.cov.rows() ||
      gt.cov.rows() != gt.mean.size()) {
    throw InputError(
        "eval",
        "FrechetDistance",
        "mean or covariance shapes differ: " + std::to_string(gt.mean.size()) +
            " vs " + std::to_string(gen.mean.size()));
  }
  FidDetails local;
  FidDetails* info = details != nullptr ? details : &local;
  double mean_term = 0.0;
  const bool single = gt.single_precision_mean && gen.single_precision_mean;
  for (Eigen::Index j = 0; j < gt.mean.size(); ++j) {
    const double diff =
        single ? static_cast<double>(static_cast<float>(gt.mean[j]) -
                                     static_cast<float>(gen.mean[j]))
               : gt.mean[j] - gen.mean[j];
    mean_term += diff * diff;
  }
  info->mean_term = mean_term;
  info->trace_gt = gt.cov.trace();
  info->trace_gen = gen.cov.trace();
  const double root = TraceSqrtProduct(gt.cov, gen.cov, info, threads);
  return mean_term + info->trace_gt + info->trace_gen - 2.0 * root;
}

template <typename Scalar>
double Fid(const RowMatrix<Scalar>& gt,
           const RowMatrix<Scalar>& gen,
           FidDetails* details,
           int threads) {
  if (gt.cols() != gen.cols()) {
    throw InputError("eval",
                     "Fid",
                     "ground truth has " + std::to_string(gt.cols()) +
                         " columns, generated " + std::to_string(gen.cols()));
  }
  Gaussian g, m;
  if (EffectiveThreads(threads) >= 2) {
    // The two fits side by side, each SYRK on one thread: no barriers
    // inside the BLAS calls, which matters on shared cores. The bits are
    // those of the threaded fits (SYRK splits its output, never a sum).
    std::exception_ptr error[2];
#pragma omp parallel sections num_threads(2)
    {
#pragma omp section
      {
        try {
          g = FitGaussian(gt, 1);
        } catch (...) {
          error[0] = std::current_exception();
        }
      }
#pragma omp section
      {
        try {
          m = FitGaussian(gen, 1);
        } catch (...) {
          error[1] = std::current_exception();
        }
      }
    }
    for (const std::exception_ptr& e : error) {
      if (e) std::rethrow_exception(e);
    }
  } else {
    g = FitGaussian(gt, 1);
    m = FitGaussian(gen, 1);
  }
  return FrechetDistance(g, m, details, threads);
}

template Gaussian FitGaussian<float>(const RowMatrix<float>&, int);
template Gaussian FitGaussian<double>(const RowMatrix<double>&, int);
template double Fid<float>(const RowMatrix<float>&,
                           const RowMatrix<float>&,
                           FidDetails*,
                           int);
template double Fid<double>(const RowMatrix<double>&,
                            const RowMatrix<double>&,
                            FidDetails*,
                            int);

}  // namespace comand::eval
