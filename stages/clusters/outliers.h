#pragma once
// Cluster outliers by the 3 sigma rule (models.md §6: "the optional automatic
// equivalent [of the paper's hand-removal] drops members farther than 3 σ
// from their centroid"; config clusters.outliers, clusters.outlier_sigma).
//
// For cluster c with members M_c, d_i = |x_i - centroid_c| (Euclidean, in
// the clustered, z-scored feature space). Member i is an outlier when
//   d_i > mean_{j in M_c}(d_j) + sigma * std_{j in M_c}(d_j),
// std the population standard deviation over the cluster's members (sums in
// double, in index order). A cluster of one member has std 0 and no outlier.
// Outliers keep their cluster id; the stage leaves them out of the label
// figures (names, dominant label, Table 1) and counts them per cluster.

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::clusters {

// d_i = |x_i - centroids[assignment[i]]| for each row of x ([N, d] f32;
// centroids [K, d] f32; assignment [N] in [0, K)): [N] f64, the square root
// of SquaredDistance (stages/kmeans/kmeans_distances.h).
std::vector<double> CentroidDistances(const RowMatrixXf& x,
                                      const RowMatrixXf& centroids,
                                      const std::vector<int32_t>& assignment);

// The outlier flags [N] (1 = outlier) of the rule above for clusters
// 0..k-1; `sigma` > 0. CHECK-fails on mismatched sizes.
std::vector<uint8_t> SigmaOutliers(const std::vector<int32_t>& assignment,
                                   const std::vector<double>& distance,
                                   int k,
                                   double sigma);

// Outliers per cluster: [k] counts of the flagged members.
std::vector<int64_t> OutliersPerCluster(const std::vector<int32_t>& assignment,
                                        const std::vector<uint8_t>& outlier,
                                        int k);

}  // namespace comand::clusters
