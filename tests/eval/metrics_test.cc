#include "eval/metrics.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "tests/eval/eval_test_util.h"

namespace comand::eval {
namespace {

using testing::RandomNormal;

// 1-d embeddings, pool 4. Distances |t_i - m_j| (rows: texts):
//   t=0: 0.1* 2.2  1.1  3.5   own rank 0
//   t=1: 0.9  1.2* 0.1  2.5   own rank 2 (0.9 and 0.1 are closer)
//   t=2: 1.9  0.2  0.9* 1.5   own rank 1
//   t=3: 2.9  0.8  1.9  0.5*  own rank 0
// Hits top-1/2/3 per block: 2, 3, 4; matching (0.1+1.2+0.9+0.5)/4 = 0.675.
// The second block is the first shifted by 10; a ninth row is a partial
// block and is ignored.
TEST(RPrecisionAndMatching, HandComputed) {
  RowMatrix<double> text(9, 1), motion(9, 1);
  const double t[4] = {0, 1, 2, 3}, m[4] = {0.1, 2.2, 1.1, 3.5};
  for (int b = 0; b < 2; ++b) {
    for (int i = 0; i < 4; ++i) {
      text(4 * b + i, 0) = t[i] + 10 * b;
      motion(4 * b + i, 0) = m[i] + 10 * b;
    }
  }
  text(8, 0) = 100;
  motion(8, 0) = -100;
  const MatchingResult r = RPrecisionAndMatching(text, motion, 4, 1);
  EXPECT_EQ(r.n_rows, 9);
  EXPECT_EQ(r.n_blocks, 2);
  EXPECT_EQ(r.n_evaluated, 8);
  EXPECT_EQ(r.hits[0], 4);
  EXPECT_EQ(r.hits[1], 6);
  EXPECT_EQ(r.hits[2], 8);
  EXPECT_DOUBLE_EQ(r.r_precision[0], 0.5);
  EXPECT_DOUBLE_EQ(r.r_precision[1], 0.75);
  EXPECT_DOUBLE_EQ(r.r_precision[2], 1.0);
  EXPECT_NEAR(r.matching_score, 0.675, 1e-12);
}

// A tie with another motion counts for the own motion (only strictly
// closer motions rank above it, as in metrics_ref._rank_of_own).
TEST(RPrecisionAndMatching, TiesFavourTheOwnMotion) {
  RowMatrix<double> text(2, 1), motion(2, 1);
  text << 0, 5;
  motion << 1, -1;  // t0: 1 vs 1 (tie); t1: own 6, other 4
  const MatchingResult r = RPrecisionAndMatching(text, motion, 2, 1);
  EXPECT_EQ(r.hits[0], 1);
  EXPECT_EQ(r.hits[1], 2);
  EXPECT_EQ(r.hits[2], 2);
  EXPECT_NEAR(r.matching_score, 3.5, 1e-12);
}

// A NaN text row: its own distance is NaN and ranks last; the NaN column
// never counts as closer for the other rows.
TEST(RPrecisionAndMatching, NanOwnDistanceRanksLast) {
  RowMatrix<float> text = RandomNormal<float>(32, 8, 1);
  RowMatrix<float> motion = text;
  motion.array() += 0.01f;
  const MatchingResult clean = RPrecisionAndMatching(text, motion);
  text(5, 3) = std::numeric_limits<float>::quiet_NaN();
  const MatchingResult r = RPrecisionAndMatching(text, motion);
  for (int k = 0; k < kTopK; ++k) {
    EXPECT_EQ(clean.hits[k], 32);
    EXPECT_EQ(r.hits[k], 31);
  }
  EXPECT_TRUE(std::isnan(r.matching_score));
}

TEST(RPrecisionAndMatching, AlignedEmbeddingsArePerfect) {
  const RowMatrix<float> text = RandomNormal<float>(320, 64, 2);
  const RowMatrix<float> motion = text + RandomNormal<float>(320, 64, 3, 1e-3);
  const MatchingResult r = RPrecisionAndMatching(text, motion);
  EXPECT_EQ(r.r_precision[0], 1.0);
  EXPECT_EQ(r.r_precision[2], 1.0);
  EXPECT_NEAR(r.matching_score, 1e-3 * std::sqrt(64.0), 1e-3);
}

// Independent texts and motions: top-k hits at chance, k / 32. 48,000 rows
// (1,500 pools); 5e-3 is about four binomial standard deviations for top-3.
TEST(RPrecisionAndMatching, ShuffledIsChance) {
  const RowMatrix<float> text = RandomNormal<float>(48000, 16, 4);
  const RowMatrix<float> motion = RandomNormal<float>(48000, 16, 5);
  const MatchingResult r = RPrecisionAndMatching(text, motion);
  for (int k = 0; k < kTopK; ++k) {
    EXPECT_NEAR(r.r_precision[k], (k + 1) / 32.0, 5e-3) << "top-" << k + 1;
  }
  // E|x - y| for x, y ~ N(0, I_16): sqrt(2) * sqrt(2) * Gamma(8.5)/Gamma(8).
  const double expected = 2.0 * std::exp(std::lgamma(8.5) - std::lgamma(8.0));
  EXPECT_NEAR(r.matching_score, expected, 0.02);
}

TEST(RPrecisionAndMatching, SameForOneAndTwoThreads) {
  const RowMatrix<float> text = RandomNormal<float>(4000, 32, 6);
  const RowMatrix<float> motion = RandomNormal<float>(4000, 32, 7);
  const MatchingResult a = RPrecisionAndMatching(text, motion, 32, 1);
  const MatchingResult b = RPrecisionAndMatching(text, motion, 32, 2);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.matching_score, b.matching_score);  // bit for bit
}

TEST(RPrecisionAndMatching, RejectsShapeMismatchAndShortInput) {
  const RowMatrix<float> a = RandomNormal<float>(64, 8, 8);
  const RowMatrix<float> b = RandomNormal<float>(64, 9, 8);
  const RowMatrix<float> c = RandomNormal<float>(31, 8, 8);
  EXPECT_THROW(RPrecisionAndMatching(a, b), InputError);
  EXPECT_THROW(RPrecisionAndMatching(c, c), InputError);
}

// Unit basis vectors: every pair of distinct rows is sqrt(2) apart, so
// Diversity = sqrt(2) * (pairs with distinct indices) / times.
TEST(Diversity, BasisVectors) {
  const int n = 50, times = 20;
  const RowMatrix<double> e = RowMatrix<double>::Identity(n, n);
  LegacyRandomState draws(7);
  const std::vector<int64_t> first = draws.Choice(n, times);
  const std::vector<int64_t> second = draws.Choice(n, times);
  int distinct = 0;
  for (int p = 0; p < times; ++p) distinct += first[p] != second[p];
  LegacyRandomState rng(7);
  EXPECT_NEAR(
      Diversity(e, times, &rng), std::sqrt(2.0) * distinct / times, 1e-15);
  LegacyRandomState rng_f(7);
  const RowMatrix<float> ef = e.cast<float>();
  EXPECT_NEAR(
      Diversity(ef, times, &rng_f), std::sqrt(2.0) * distinct / times, 1e-6);
}

TEST(Diversity, IdenticalRowsGiveZero) {
  const RowMatrix<float> same = RowMatrix<float>::Constant(40, 6, 0.25f);
  LegacyRandomState rng(0);
  EXPECT_EQ(Diversity(same, 20, &rng), 0.0);
}

TEST(Diversity, RejectsMoreTimesThanRows) {
  const RowMatrix<float> a = RandomNormal<float>(10, 4, 0);
  LegacyRandomState rng(0);
  EXPECT_THROW(Diversity(a, 11, &rng), InputError);
  EXPECT_THROW(Diversity(a, 0, &rng), InputError);
}

// Text t's repeats are (t + 1) e_r: distinct repeats are (t + 1) sqrt(2)
// apart, so the mean over texts 1, 2, 3 is 2 sqrt(2) (distinct / times).
TEST(MultiModality, ScaledBasisVectors) {
  const int texts = 3, repeats = 5, times = 3;
  RowMatrix<double> a = RowMatrix<double>::Zero(texts * repeats, repeats);
  for (int t = 0; t < texts; ++t) {
    for (int r = 0; r < repeats; ++r) a(t * repeats + r, r) = t + 1;
  }
  LegacyRandomState draws(11);
  const std::vector<int64_t> first = draws.Choice(repeats, times);
  const std::vector<int64_t> second = draws.Choice(repeats, times);
  int distinct = 0;
  for (int p = 0; p < times; ++p) distinct += first[p] != second[p];
  LegacyRandomState rng(11);
  EXPECT_NEAR(MultiModality(a, repeats, times, &rng),
              2.0 * std::sqrt(2.0) * distinct / times,
              1e-14);
  EXPECT_THROW(MultiModality(a, repeats, repeats, &rng), InputError);
  EXPECT_THROW(MultiModality(a, 4, 2, &rng), InputError);  // 15 % 4 != 0
}

// 1, 2, 3, 4: mean 2.5, population std sqrt(1.25), CI 1.96 sqrt(1.25) / 2.
TEST(MeanAndInterval, HandComputed) {
  const MeanInterval r = MeanAndInterval({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(r.mean, 2.5);
  EXPECT_NEAR(r.ci, 1.96 * std::sqrt(1.25) / 2.0, 1e-15);
  const MeanInterval one = MeanAndInterval({0.7});
  EXPECT_EQ(one.mean, 0.7);
  EXPECT_EQ(one.ci, 0.0);
  EXPECT_THROW(MeanAndInterval({}), InputError);
}

TEST(MeanAndInterval, ElementWise) {
  const std::vector<MeanInterval> r =
      MeanAndIntervalEach({{0.1, 0.5}, {0.3, 0.5}});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0].mean, 0.2, 1e-15);
  EXPECT_NEAR(r[0].ci, 1.96 * 0.1 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(r[1].ci, 0.0);
  EXPECT_THROW(MeanAndIntervalEach({{0.1, 0.2}, {0.3}}), InputError);
}

TEST(EvaluatePass, DrawsMotionThenGroundTruth) {
  const RowMatrix<float> text = RandomNormal<float>(96, 16, 20);
  const RowMatrix<float> motion = RandomNormal<float>(96, 16, 21);
  const RowMatrix<float> gt = RandomNormal<float>(80, 16, 22);
  const PassResult r = EvaluatePass(text, motion, &gt, 32, 40, 9u, 1);
  LegacyRandomState rng(9);
  EXPECT_EQ(r.diversity, Diversity(motion, 40, &rng));
  EXPECT_EQ(r.diversity_gt, Diversity(gt, 40, &rng));
  EXPECT_EQ(r.fid, Fid(gt, motion, nullptr, 1));
  EXPECT_TRUE(r.has_gt);
  const PassResult no_gt =
      EvaluatePass<float>(text, motion, nullptr, 32, 40, 9u);
  EXPECT_FALSE(no_gt.has_gt);
  EXPECT_EQ(no_gt.matching.hits, r.matching.hits);
}

}  // namespace
}  // namespace comand::eval
