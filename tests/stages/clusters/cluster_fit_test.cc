#include "stages/clusters/cluster_fit.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::clusters {
namespace {

// Rows 0-19: two tight groups at (0, 0) and (10, 0) (the train windows);
// rows 20-29: a far group at (0, 100) that only the full fit sees.
RowMatrixXf Points(std::vector<uint8_t>* train) {
  RowMatrixXf x(30, 2);
  train->assign(30, 0);
  for (int i = 0; i < 30; ++i) {
    const float jitter = 0.01f * static_cast<float>(i % 5);
    if (i < 20) {
      x.row(i) << (i % 2 ? 10.0f : 0.0f) + jitter, jitter;
      (*train)[i] = 1;
    } else {
      x.row(i) << jitter, 100.0f + jitter;
    }
  }
  return x;
}

KMeansOptions Options() {
  KMeansOptions o;
  o.k = 2;
  o.n_init = 4;
  o.seed = 7;
  o.threads = 1;
  return o;
}

TEST(FitClusters, TrainFitAssignsEveryWindowToTheNearestTrainCentroid) {
  std::vector<uint8_t> train;
  const RowMatrixXf x = Points(&train);
  const KMeansResult km = FitClusters(x, train, Options());
  ASSERT_EQ(km.assignment.size(), 30u);
  // The centroids are the two train groups; the far group is not one.
  for (int c = 0; c < 2; ++c) EXPECT_LT(std::abs(km.centroids(c, 1)), 1.0f);
  const int32_t origin = km.centroids(0, 0) < 5 ? 0 : 1;
  double inertia = 0;
  for (int i = 0; i < 30; ++i) {
    ASSERT_GE(km.assignment[i], 0);
    ASSERT_LT(km.assignment[i], 2);
    const int32_t expected = i >= 20 || i % 2 == 0 ? origin : 1 - origin;
    EXPECT_EQ(km.assignment[i], expected) << "row " << i;
    inertia += (x.row(i) - km.centroids.row(km.assignment[i])).squaredNorm();
  }
  EXPECT_NEAR(km.inertia, inertia, 1e-6 * inertia);  // over all rows
}

TEST(FitClusters, FullFitIsPlainKMeans) {
  std::vector<uint8_t> train;
  const RowMatrixXf x = Points(&train);
  const std::vector<uint8_t> all(30, 1);
  const KMeansResult km = FitClusters(x, all, Options());
  const KMeansResult plain = KMeans(x, Options());
  EXPECT_EQ(km.assignment, plain.assignment);
  EXPECT_TRUE(km.centroids == plain.centroids);
  // The far group now has a centroid of its own.
  EXPECT_GT(std::max(km.centroids(0, 1), km.centroids(1, 1)), 50.0f);
}

TEST(FitClusters, TooFewTrainWindowsNameTheKey) {
  std::vector<uint8_t> fit(30, 0);
  fit[0] = fit[1] = 1;
  std::vector<uint8_t> train;
  try {
    FitClusters(Points(&train), fit, Options());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clusters.fit"), std::string::npos);
  }
}

TEST(NearestCentroid, LowestIdOnTies) {
  RowMatrixXf c(3, 1);
  c << 1, -1, 1;
  const float x = 0;
  float d = -1;
  EXPECT_EQ(NearestCentroid(&x, c, &d), 0);
  EXPECT_EQ(d, 1.0f);
}

}  // namespace
}  // namespace comand::clusters
