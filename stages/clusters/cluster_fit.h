#pragma once
// k-means on a chosen set of windows (clusters.fit, models.md §6): fitted on
// every clustered window, or on the train-split motions' windows only, the
// others then assigned to their nearest centroid.

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"
#include "stages/kmeans/kmeans.h"

namespace comand::clusters {

// k-means (stages/kmeans/kmeans.h) on the rows of `x` ([N, d] f32) whose fit
// flag is set (fit: [N]; all set: exactly KMeans(x, options)). The fitted
// rows keep their k-means assignment; every other row goes to its nearest
// centroid by SquaredDistance (the lowest id on ties). `inertia` is then the
// sum of squared distances of all N rows (f64, in row order). Throws
// InputError (clusters.fit) when fewer than k rows are set.
KMeansResult FitClusters(const RowMatrixXf& x,
                         const std::vector<uint8_t>& fit,
                         const KMeansOptions& options);

// The nearest centroid of a row ([d] f32; centroids [K, d] f32), the lowest
// id on ties, and its squared distance.
int32_t NearestCentroid(const float* row,
                        const RowMatrixXf& centroids,
                        float* squared_distance);

}  // namespace comand::clusters
