#include "stages/clusters/outliers.h"

#include <cmath>

#include <glog/logging.h>

#include "stages/kmeans/kmeans_distances.h"

namespace comand::clusters {

std::vector<double> CentroidDistances(const RowMatrixXf& x,
                                      const RowMatrixXf& centroids,
                                      const std::vector<int32_t>& assignment) {
  CHECK_EQ(static_cast<int64_t>(assignment.size()), x.rows());
  CHECK_EQ(x.cols(), centroids.cols());
  std::vector<double> d(assignment.size());
  for (size_t i = 0; i < assignment.size(); ++i) {
    CHECK(assignment[i] >= 0 && assignment[i] < centroids.rows());
    d[i] = std::sqrt(static_cast<double>(
        SquaredDistance(x.row(static_cast<Eigen::Index>(i)).data(),
                        centroids.row(assignment[i]).data(),
                        static_cast<int>(x.cols()))));
  }
  return d;
}

std::vector<uint8_t> SigmaOutliers(const std::vector<int32_t>& assignment,
                                   const std::vector<double>& distance,
                                   int k,
                                   double sigma) {
  CHECK_EQ(assignment.size(), distance.size());
  CHECK_GT(sigma, 0.0);
  std::vector<double> sum(k, 0.0), count(k, 0.0), sq(k, 0.0);
  for (size_t i = 0; i < assignment.size(); ++i) {
    CHECK(assignment[i] >= 0 && assignment[i] < k);
    sum[assignment[i]] += distance[i];
    count[assignment[i]] += 1;
  }
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int c = assignment[i];
    const double dev = distance[i] - sum[c] / count[c];
    sq[c] += dev * dev;
  }
  std::vector<uint8_t> outlier(assignment.size(), 0);
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int c = assignment[i];
    const double mean = sum[c] / count[c], sd = std::sqrt(sq[c] / count[c]);
    outlier[i] = distance[i] > mean + sigma * sd ? 1 : 0;
  }
  return outlier;
}

std::vector<int64_t> OutliersPerCluster(const std::vector<int32_t>& assignment,
                                        const std::vector<uint8_t>& outlier,
                                        int k) {
  CHECK_EQ(assignment.size(), outlier.size());
  std::vector<int64_t> counts(k, 0);
  for (size_t i = 0; i < assignment.size(); ++i)
    counts[assignment[i]] += outlier[i];
  return counts;
}

}  // namespace comand::clusters
