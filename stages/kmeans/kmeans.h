#pragma once
// k-means for the clustering stage (models.md §6): scikit-learn's greedy
// k-means++ seeding, `n_init` restarts keeping the lowest inertia, and Lloyd
// iterations accelerated with Hamerly's bounds (the same assignments as plain
// Lloyd) under scikit-learn's stopping rule.
//
// Data are float32; centroid sums, inertia and all reductions are float64 over
// fixed chunks of points in index order, so results are the same bits for any
// thread count (style.md §11). Distances (SquaredDistance) are computed by the
// blocked SIMD kernels of kmeans_distances.h, 16 points against a tile of
// centres at a time, for the seeding's candidate trials and for every full
// assignment; they reproduce the scalar definition bit for bit on any CPU.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pipeline/core/config.h"
#include "pipeline/core/eigen_types.h"
#include "pipeline/core/options.h"
#include "stages/kmeans/kmeans_distances.h"

namespace comand::clusters {

struct KMeansOptions {
  int k = 30;          // clusters (the paper's K)
  int n_init = 10;     // k-means++ restarts; the lowest inertia wins
  int max_iter = 300;  // Lloyd iterations per restart
  double tol = 1e-4;   // relative to mean(var(x, axis=0)), as scikit-learn
  uint64_t seed = 0;   // restart r draws from std::mt19937_64(seed + r)
  int threads = 0;     // OpenMP threads; 0: all cores
  // Throws InputError naming the first bad key (`clusters.k`, ...) of `node`.
  void Check(const ConfigNode& node) const;
};

// The fields: keys k, n_init, max_iter, tol (in the `clusters` section);
// seed and threads are not keys (from the run).
const OptionList<KMeansOptions>& KMeansOptionFields();

// Reads k, n_init, max_iter and tol of the `clusters` section `node` (absent
// keys keep their defaults) and Check()s them. Unknown keys are left to the
// stage, whose section holds more keys; seed and threads come from the run.
KMeansOptions ReadKMeansOptions(const ConfigNode& node);

struct KMeansResult {
  RowMatrixXf centroids;            // [K, d] f32
  std::vector<int32_t> assignment;  // [N], in [0, K)
  double inertia = 0.0;             // sum of squared distances to centroids
  int iterations = 0;               // Lloyd iterations of the best restart
  int best_init = 0;                // index r of the best restart
  // Wall seconds per phase, summed over restarts (profiling only; not part
  // of the deterministic result; LloydFromCentroids fills the last two).
  double seeding_seconds = 0.0;       // k-means++
  double first_assign_seconds = 0.0;  // first full assignment and its sums
  double lloyd_seconds = 0.0;         // the other Lloyd iterations
};

// Clusters the rows of `x` ([N, d] f32, N >= k) with options.n_init restarts
// and returns the lowest-inertia one (the lowest r on ties). The result is
// the same bits for any options.threads. Throws InputError when N < k or x
// has no columns; CHECK-fails on invalid options (call Check first).
KMeansResult KMeans(const RowMatrixXf& x, const KMeansOptions& options);

// Greedy k-means++ (scikit-learn's variant: 2 + floor(ln k) candidates per
// centre, keeping the one that lowers the potential most), drawing from
// `rng_seed` with std::mt19937_64. Returns [k, d] f32 rows of x.
RowMatrixXf KMeansPlusPlus(const RowMatrixXf& x,
                           int k,
                           uint64_t rng_seed,
                           int threads);

// One Hamerly-Lloyd run from `initial_centroids` ([k, d] f32) with the
// options' max_iter, tol and threads (k, n_init and seed are ignored).
// best_init is 0.
KMeansResult LloydFromCentroids(const RowMatrixXf& x,
                                const RowMatrixXf& initial_centroids,
                                const KMeansOptions& options);

// Per-dimension statistics of a z-scoring: x' = (x - mean) / std.
struct ZScoreStats {
  Eigen::VectorXd mean;  // [d] f64
  Eigen::VectorXd std;   // [d] f64, population std floored at 1e-12
};

// Z-scores each column of *x ([N, d] f32) in place; returns the statistics.
ZScoreStats ZScore(RowMatrixXf* x);

}  // namespace comand::clusters
