#pragma once
// Principal component analysis for the clusters stage's pca_raw and
// mean_std_pca features (models.md §6), deterministic: the same bits for
// any thread count and on every run.
//
// The mean and the covariance S = sum_i (x_i - mean)(x_i - mean)^T /
// max(1, n - 1) are taken over the fit rows only (all rows, or the
// train-split windows; clusters.fit) and accumulated in double in row order.
// The top `components` eigenvectors of S (largest eigenvalue first) are:
//   - D <= kPcaFullSolveMaxDims: Eigen's SelfAdjointEigenSolver on S;
//   - otherwise (the raw 67 x 41 window, D = 2747, where a full solve takes
//     ~20 s on one core): subspace iteration from a fixed start on a block of
//     p = min(D, 2 m + 8) vectors, each step Z = S Q followed by a
//     Rayleigh-Ritz step (SelfAdjointEigenSolver on the p x p matrix
//     Q^T S Q), until every wanted Ritz pair has a residual
//     |S u - theta u| <= 1e-7 * theta_max (at most 500 steps).
// Each eigenvector's sign is fixed so that its largest-|.| component (the
// lowest index on ties) is positive, so the projection does not flip between
// runs or solvers.
//
// Eigen's general matrix products are multi-threaded under OpenMP with a
// blocking that depends on the thread count, so the whole computation runs
// with Eigen held to one thread (the callers' own loops stay parallel).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pipeline/core/eigen_types.h"

namespace comand::clusters {

// The largest dimension solved with the full eigen-decomposition.
constexpr int64_t kPcaFullSolveMaxDims = 512;

struct PcaModel {
  Eigen::RowVectorXd mean;   // [D] f64, over the fit rows
  Eigen::MatrixXd basis;     // [D, m] f64, orthonormal columns, best first
  Eigen::VectorXd variance;  // [m] f64 eigenvalues of S, largest first
  int iterations = 0;        // subspace steps (0: full solve)
};

// Fits a PCA of `components` (1 <= m <= D) components to the rows of `x`
// ([N, D] f32) whose `fit` flag is non-zero (fit: [N], or empty for all
// rows). CHECK-fails on bad sizes or fewer than 2 fit rows.
PcaModel FitPca(const RowMatrixXf& x,
                const std::vector<uint8_t>& fit,
                int components);

// The scores (x_i - mean) . basis of every row of `x` ([N, D] f32):
// [N, m] f32.
RowMatrixXf ProjectPca(const RowMatrixXf& x, const PcaModel& model);

// Flips the sign of each column of *vectors ([D, m]) so that its
// largest-|.| entry (the lowest index on ties) is positive.
void FixEigenvectorSigns(Eigen::MatrixXd* vectors);

}  // namespace comand::clusters
