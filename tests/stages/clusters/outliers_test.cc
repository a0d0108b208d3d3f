#include "stages/clusters/outliers.h"

#include <cmath>

#include <gtest/gtest.h>

namespace comand::clusters {
namespace {

// Cluster 0: 20 members at distance 1 and one at 10; cluster 1: members at
// 1, 2, 3 (no outlier); cluster 2: one member.
struct Fixture {
  std::vector<int32_t> assignment;
  std::vector<double> distance;
};

Fixture HandMade() {
  Fixture f;
  for (int i = 0; i < 20; ++i) {
    f.assignment.push_back(0);
    f.distance.push_back(1.0);
  }
  f.assignment.push_back(0);
  f.distance.push_back(10.0);  // index 20: the far one
  for (double d : {1.0, 2.0, 3.0}) {
    f.assignment.push_back(1);
    f.distance.push_back(d);
  }
  f.assignment.push_back(2);
  f.distance.push_back(7.0);
  return f;
}

TEST(SigmaOutliers, FlagsTheOneFarMember) {
  const Fixture f = HandMade();
  const std::vector<uint8_t> out =
      SigmaOutliers(f.assignment, f.distance, 3, 3.0);
  ASSERT_EQ(out.size(), f.assignment.size());
  for (size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out[i], i == 20 ? 1 : 0) << "member " << i;
  const std::vector<int64_t> counts = OutliersPerCluster(f.assignment, out, 3);
  EXPECT_EQ(counts, (std::vector<int64_t>{1, 0, 0}));
}

TEST(SigmaOutliers, HugeSigmaFlagsNone) {
  const Fixture f = HandMade();
  for (uint8_t o : SigmaOutliers(f.assignment, f.distance, 3, 1e6))
    EXPECT_EQ(o, 0);
}

TEST(SigmaOutliers, ThresholdIsMeanPlusSigmaPopulationStd) {
  // d = 1, 2, 3: mean 2, population std sqrt(2/3) = 0.8165; at sigma 1 the
  // threshold is 2.8165, so only d = 3 is out (the sample std, 1, would
  // leave it in).
  const std::vector<int32_t> a = {0, 0, 0};
  EXPECT_EQ(SigmaOutliers(a, {1, 2, 3}, 1, 1.0),
            (std::vector<uint8_t>{0, 0, 1}));
  EXPECT_EQ(SigmaOutliers(a, {1, 2, 3}, 1, 1.3),
            (std::vector<uint8_t>{0, 0, 0}));
}

TEST(CentroidDistances, IsTheEuclideanDistanceToTheOwnCentroid) {
  RowMatrixXf x(3, 2), c(2, 2);
  x << 3, 4, 0, 1, 1, 1;
  c << 0, 0, 1, 1;
  const std::vector<double> d = CentroidDistances(x, c, {0, 1, 0});
  EXPECT_DOUBLE_EQ(d[0], 5.0);
  EXPECT_DOUBLE_EQ(d[1], 1.0);
  EXPECT_DOUBLE_EQ(d[2], std::sqrt(2.0));
}

}  // namespace
}  // namespace comand::clusters
