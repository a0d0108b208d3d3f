#pragma once
// Internal to comand_tsne: the two t-SNE gradients. Not installed API.

#include "pipeline/core/eigen_types.h"
#include "stages/tsne/tsne.h"

namespace comand::tsne::internal {

// Gradient of KL(P || Q) with respect to y [N, 2] f64, written to *grad
// [N, 2]: 4 * sum_j (exaggeration * p_ij - q_ij) (1 + |y_i - y_j|^2)^-1
// (y_i - y_j). `p` is the dense joint P [N, N]
// f32 (half the memory traffic of f64; sums are f64).
void ExactGradient(const RowMatrixXf& p,
                   const RowMatrixXd& y,
                   double exaggeration,
                   int threads,
                   RowMatrixXd* grad);

// The same gradient with P sparse (the attractive part is exact over its
// non-zeros) and the repulsive part approximated by a quadtree: a cell whose
// width / distance to its centre of mass is below theta counts as one point.
void BarnesHutGradient(const SparseMatrixD& p,
                       const RowMatrixXd& y,
                       double exaggeration,
                       double theta,
                       int threads,
                       RowMatrixXd* grad);

}  // namespace comand::tsne::internal
