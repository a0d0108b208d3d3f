#include "stages/kmeans/label_metrics.h"

#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::clusters {
namespace {

using Labels = std::vector<int32_t>;

TEST(LabelMetrics, PermutedLabelsArePerfect) {
  const Labels truth = {0, 0, 1, 1, 2, 2};
  const Labels pred = {5, 5, 3, 3, 9, 9};
  EXPECT_DOUBLE_EQ(NormalizedMutualInfo(pred, truth), 1.0);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(pred, truth), 1.0);
  EXPECT_DOUBLE_EQ(Purity(pred, truth), 1.0);
}

TEST(LabelMetrics, SingleClusterBothIsPerfect) {
  const Labels truth = {3, 3, 3}, pred = {0, 0, 0};
  EXPECT_EQ(NormalizedMutualInfo(pred, truth), 1.0);
  EXPECT_EQ(AdjustedRandIndex(pred, truth), 1.0);
}

TEST(LabelMetrics, IndependentLabelingsByHand) {
  // Contingency all ones: MI = 0; pairs tp = 0, fp = fn = 4, tn = 4, so
  // ARI = 2 (0 - 16) / (4 * 8 + 4 * 8) = -0.5.
  const Labels truth = {0, 0, 1, 1}, pred = {0, 1, 0, 1};
  EXPECT_EQ(NormalizedMutualInfo(pred, truth), 0.0);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(pred, truth), -0.5);
  EXPECT_DOUBLE_EQ(Purity(pred, truth), 0.5);
}

TEST(LabelMetrics, SplitClusterByHand) {
  // truth {0,0,0,1,1,1}, pred {0,0,1,1,2,2}: contingency [[2,1,0],[0,1,2]].
  const Labels truth = {0, 0, 0, 1, 1, 1}, pred = {0, 0, 1, 1, 2, 2};
  // MI = (4/6) ln(6*2/(3*2)) + (2/6) ln(6*1/(3*2)) = (2/3) ln 2;
  // H(truth) = ln 2, H(pred) = ln 3.
  const double nmi =
      (2.0 / 3.0) * std::log(2.0) / (0.5 * (std::log(2.0) + std::log(3.0)));
  EXPECT_NEAR(NormalizedMutualInfo(pred, truth), nmi, 1e-15);
  // sum n_ij^2 = 10, rows 18, cols 12: tp = 4, fp = 2, fn = 8, tn = 16;
  // ARI = 2 (64 - 16) / (12 * 24 + 6 * 18) = 96 / 396.
  EXPECT_NEAR(AdjustedRandIndex(pred, truth), 96.0 / 396.0, 1e-15);
  EXPECT_DOUBLE_EQ(Purity(pred, truth), 5.0 / 6.0);
}

TEST(LabelMetrics, IgnoresUnlabelledItems) {
  const Labels truth = {0, -1, 0, 1, -1, 1}, pred = {4, 0, 4, 7, 1, 7};
  EXPECT_DOUBLE_EQ(NormalizedMutualInfo(pred, truth), 1.0);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(pred, truth), 1.0);
  EXPECT_DOUBLE_EQ(Purity(pred, truth), 1.0);
}

TEST(LabelMetrics, ThrowsOnSizeMismatch) {
  EXPECT_THROW(Purity({0, 1}, {0}), InputError);
}

std::string PyList(const Labels& v) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  s << "]";
  return s.str();
}

// Asks scikit-learn for NMI and ARI of random labelings; skips without it.
TEST(LabelMetrics, MatchesScikitLearn) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    const int n = 300 + 200 * trial, classes = 3 + 4 * trial;
    Labels truth(n), pred(n);
    for (int i = 0; i < n; ++i) {
      truth[i] = static_cast<int32_t>(rng() % classes);
      // Correlated with truth half of the time.
      pred[i] = (rng() % 2) ? truth[i] : static_cast<int32_t>(rng() % 5);
    }
    const std::string cmd =
        "/usr/bin/python3 -c \"from sklearn.metrics import "
        "normalized_mutual_info_score as n, adjusted_rand_score as a; t=" +
        PyList(truth) + "; p=" + PyList(pred) +
        "; print(repr(n(t, p)), repr(a(t, p)))\" 2>/dev/null";
    FILE* pipe = popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    double nmi = 0, ari = 0;
    const int got = std::fscanf(pipe, "%lf %lf", &nmi, &ari);
    if (pclose(pipe) != 0 || got != 2) GTEST_SKIP() << "no scikit-learn";
    EXPECT_NEAR(NormalizedMutualInfo(pred, truth), nmi, 1e-12);
    EXPECT_NEAR(AdjustedRandIndex(pred, truth), ari, 1e-12);
  }
}

}  // namespace
}  // namespace comand::clusters
