#pragma once
// t-SNE (van der Maaten & Hinton 2008) with the Barnes-Hut gradient (van der
// Maaten 2014), following scikit-learn's TSNE: squared Euclidean input
// distances, a per-point binary search on the Gaussian precision for the
// perplexity, symmetrised joint P, early exaggeration, momentum 0.5 -> 0.8
// and delta-bar-delta gains. Deterministic for a seed, and the same bits for
// any thread count (per-point rows, sums in index order; style.md §11).

#include <cstdint>
#include <string>

#include <Eigen/SparseCore>

#include "pipeline/core/eigen_types.h"

namespace comand::tsne {

// learning_rate value that selects sklearn's "auto" rule:
// max(N / early_exaggeration / 4, 50).
constexpr double kAutoLearningRate = 0.0;

struct TsneOptions {
  double perplexity = 30;          // effective neighbours; 0 < p < N
  int iterations = 1000;           // total descent steps, exaggeration included
  double learning_rate = 200;      // step size; kAutoLearningRate (<= 0): auto
  double early_exaggeration = 12;  // P multiplier during the first phase
  int exaggeration_iterations = 250;  // steps of the first phase (momentum 0.5)
  double theta = 0.5;      // Barnes-Hut opening angle (cell width/dist)
  int exact_below = 2000;  // N below which the exact O(N^2) path runs
  uint64_t seed = 0;       // std::mt19937_64 seed of the initialisation
  int threads = 0;         // 0: all cores; results do not depend on it
  // Throws InputError(source, "tsne.<field>", ...) for the first bad field.
  void Check(const std::string& source) const;
};

// Embeds the rows of x [N, d] f32 into the plane: returns [N, 2] f32, row i
// is the position of x.row(i). N < exact_below uses all-pairs affinities and
// the exact gradient; otherwise affinities over the min(N-1, 3*perplexity+1)
// nearest neighbours (exact kNN, O(N^2 d)) and the Barnes-Hut gradient.
// The exact path holds all-pairs P: about 40 N^2 bytes at its peak (1.3 GB
// for N = 5600). Runs exactly `iterations` steps (no early stopping).
// Throws InputError naming `source` when N < 4, d < 1, a value is not finite,
// perplexity >= N, or an option is out of range.
RowMatrixXf Tsne(const RowMatrixXf& x,
                 const TsneOptions& options,
                 const std::string& source = "tsne");

// Row-major sparse matrix of affinities, [N, N] f64.
using SparseMatrixD = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// The conditional affinities p_{j|i} [N, N] f64, sparse: row i holds the
// `num_neighbors` nearest neighbours of x.row(i) (squared Euclidean, ties by
// index; the point itself excluded), with p_{j|i} proportional to
// exp(-beta_i * d_ij^2) and beta_i chosen so that the row's entropy (nats)
// equals log(perplexity). Rows sum to 1. Requires 1 <= num_neighbors < N.
SparseMatrixD ConditionalAffinities(const RowMatrixXf& x,
                                    double perplexity,
                                    int num_neighbors,
                                    int threads);

// The joint affinities (P + P^T) / sum(P + P^T) of a conditional matrix.
SparseMatrixD SymmetrizeAffinities(const SparseMatrixD& conditional);

}  // namespace comand::tsne
