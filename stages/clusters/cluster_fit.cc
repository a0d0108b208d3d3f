#include "stages/clusters/cluster_fit.h"

#include <algorithm>
#include <limits>
#include <string>

#include "pipeline/core/error.h"
#include "stages/kmeans/kmeans_distances.h"

namespace comand::clusters {

int32_t NearestCentroid(const float* row,
                        const RowMatrixXf& centroids,
                        float* squared_distance) {
  int32_t best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  const int d = static_cast<int>(centroids.cols());
  for (Eigen::Index c = 0; c < centroids.rows(); ++c) {
    const float dist = SquaredDistance(row, centroids.row(c).data(), d);
    if (dist < best_d) {
      best_d = dist;
      best = static_cast<int32_t>(c);
    }
  }
  if (squared_distance != nullptr) *squared_distance = best_d;
  return best;
}

KMeansResult FitClusters(const RowMatrixXf& x,
                         const std::vector<uint8_t>& fit,
                         const KMeansOptions& options) {
  std::vector<int64_t> rows;
  for (int64_t i = 0; i < x.rows(); ++i) {
    if (fit[i]) rows.push_back(i);
  }
  if (static_cast<int64_t>(rows.size()) == x.rows()) return KMeans(x, options);
  if (static_cast<int64_t>(rows.size()) <= options.k) {
    throw InputError("clusters",
                     "clusters.fit",
                     std::to_string(rows.size()) +
                         " train-split windows to fit k = " +
                         std::to_string(options.k) + " clusters");
  }
  RowMatrixXf fitted(rows.size(), x.cols());
  for (size_t r = 0; r < rows.size(); ++r) fitted.row(r) = x.row(rows[r]);
  KMeansResult km = KMeans(fitted, options);
  std::vector<int32_t> assignment(x.rows(), -1);
  for (size_t r = 0; r < rows.size(); ++r)
    assignment[rows[r]] = km.assignment[r];
  double inertia = 0;
  const int d = static_cast<int>(x.cols());
  for (int64_t i = 0; i < x.rows(); ++i) {
    float dist = 0;
    if (assignment[i] < 0) {
      assignment[i] = NearestCentroid(x.row(i).data(), km.centroids, &dist);
    } else {
      dist = SquaredDistance(
          x.row(i).data(), km.centroids.row(assignment[i]).data(), d);
    }
    inertia += dist;
  }
  km.assignment = std::move(assignment);
  km.inertia = inertia;
  return km;
}

}  // namespace comand::clusters
