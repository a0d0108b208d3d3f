#include "stages/tsne/tsne.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "stages/tsne/tsne_gradient.h"

namespace comand::tsne {
namespace {

// num_blobs Gaussian blobs (std 1) of `per_blob` points in `dim` dimensions,
// centres 20 apart along distinct axes. *label gets each point's blob.
RowMatrixXf Blobs(int num_blobs,
                  int per_blob,
                  int dim,
                  std::vector<int>* label) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.7f, 1.7f);  // std ~ 1
  RowMatrixXf x(num_blobs * per_blob, dim);
  label->clear();
  for (int b = 0; b < num_blobs; ++b) {
    for (int k = 0; k < per_blob; ++k) {
      const int i = b * per_blob + k;
      for (int c = 0; c < dim; ++c) x(i, c) = u(rng);
      x(i, b % dim) += 20.0f * (1 + b / dim);
      label->push_back(b);
    }
  }
  return x;
}

RowMatrixXf RandomData(int n, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  RowMatrixXf x(n, dim);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c) x(i, c) = u(rng);
  return x;
}

// Fraction of points whose nearest embedded neighbour has their label.
double NearestNeighbourAgreement(const RowMatrixXf& y,
                                 const std::vector<int>& label) {
  int agree = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    float best = INFINITY;
    Eigen::Index best_j = -1;
    for (Eigen::Index j = 0; j < y.rows(); ++j) {
      if (j == i) continue;
      const float d = (y.row(i) - y.row(j)).squaredNorm();
      if (d < best) best = d, best_j = j;
    }
    agree += label[best_j] == label[i];
  }
  return static_cast<double>(agree) / y.rows();
}

// Mean inter-blob over mean intra-blob embedded distance.
double SeparationRatio(const RowMatrixXf& y, const std::vector<int>& label) {
  double inter = 0, intra = 0;
  int64_t n_inter = 0, n_intra = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < y.rows(); ++j) {
      const double d = (y.row(i) - y.row(j)).norm();
      if (label[i] == label[j]) {
        intra += d, ++n_intra;
      } else {
        inter += d, ++n_inter;
      }
    }
  }
  return (inter / n_inter) / (intra / n_intra);
}

bool SameBits(const RowMatrixXf& a, const RowMatrixXf& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0;
}

TsneOptions FastOptions() {
  TsneOptions options;
  options.iterations = 500;
  options.exaggeration_iterations = 250;
  return options;
}

TEST(Tsne, ExactSeparatesBlobs) {
  std::vector<int> label;
  const RowMatrixXf x = Blobs(5, 60, 10, &label);
  const RowMatrixXf y = Tsne(x, FastOptions());
  ASSERT_EQ(y.rows(), 300);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_TRUE(y.allFinite());
  EXPECT_EQ(NearestNeighbourAgreement(y, label), 1.0);
  EXPECT_GT(SeparationRatio(y, label), 3.0);
}

TEST(Tsne, BarnesHutSeparatesBlobs) {
  std::vector<int> label;
  const RowMatrixXf x = Blobs(5, 60, 10, &label);
  TsneOptions options = FastOptions();
  options.exact_below = 0;  // force Barnes-Hut
  const RowMatrixXf y = Tsne(x, options);
  EXPECT_TRUE(y.allFinite());
  EXPECT_EQ(NearestNeighbourAgreement(y, label), 1.0);
  EXPECT_GT(SeparationRatio(y, label), 3.0);
}

TEST(BarnesHutGradient, MatchesExactGradient) {
  const RowMatrixXf x = RandomData(80, 4, 3);
  const SparseMatrixD joint =
      SymmetrizeAffinities(ConditionalAffinities(x, 10, 79, 1));
  const RowMatrixXf dense = RowMatrixXd(joint).cast<float>();
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 3);
  RowMatrixXd y(80, 2);
  for (Eigen::Index k = 0; k < y.size(); ++k) y.data()[k] = g(rng);
  RowMatrixXd exact, bh0, bh5;
  internal::ExactGradient(dense, y, 12.0, 2, &exact);
  // theta = 0 opens every cell: the exact sum in another order.
  internal::BarnesHutGradient(joint, y, 12.0, 0.0, 2, &bh0);
  internal::BarnesHutGradient(joint, y, 12.0, 0.5, 2, &bh5);
  // P in f32 for the exact path: agreement to f32 precision.
  EXPECT_LT((bh0 - exact).cwiseAbs().maxCoeff(),
            1e-6 * exact.cwiseAbs().maxCoeff());
  EXPECT_LT((bh5 - exact).norm(), 0.05 * exact.norm());
}

TEST(Tsne, SameSeedSameBits) {
  std::vector<int> label;
  const RowMatrixXf x = Blobs(4, 30, 6, &label);
  for (int exact_below : {2000, 0}) {
    TsneOptions options = FastOptions();
    options.perplexity = 15;
    options.exact_below = exact_below;
    options.seed = 42;
    EXPECT_TRUE(SameBits(Tsne(x, options), Tsne(x, options)));
    TsneOptions other = options;
    other.seed = 43;
    EXPECT_FALSE(SameBits(Tsne(x, options), Tsne(x, other)));
  }
}

TEST(Tsne, SameBitsForOneAndTwoThreads) {
  std::vector<int> label;
  const RowMatrixXf x = Blobs(4, 40, 6, &label);
  for (int exact_below : {2000, 0}) {
    TsneOptions options = FastOptions();
    options.perplexity = 15;
    options.exact_below = exact_below;
    options.threads = 1;
    const RowMatrixXf one = Tsne(x, options);
    options.threads = 2;
    EXPECT_TRUE(SameBits(one, Tsne(x, options))) << exact_below;
  }
}

// Entropy (nats) of each row of a row-stochastic sparse matrix.
std::vector<double> RowEntropies(const SparseMatrixD& p) {
  std::vector<double> h;
  for (Eigen::Index i = 0; i < p.outerSize(); ++i) {
    double e = 0, sum = 0;
    for (SparseMatrixD::InnerIterator it(p, i); it; ++it) {
      sum += it.value();
      if (it.value() > 0) e -= it.value() * std::log(it.value());
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << "row " << i;
    h.push_back(e);
  }
  return h;
}

TEST(ConditionalAffinities, EntropyMatchesPerplexity) {
  const RowMatrixXf x = RandomData(200, 5, 11);
  for (double perplexity : {5.0, 30.0}) {
    for (int k : {199, static_cast<int>(3 * perplexity + 1)}) {
      const SparseMatrixD p = ConditionalAffinities(x, perplexity, k, 2);
      ASSERT_EQ(p.nonZeros(), 200 * k);
      for (double h : RowEntropies(p)) {
        EXPECT_NEAR(h, std::log(perplexity), 1e-3) << perplexity << " " << k;
      }
    }
  }
}

TEST(ConditionalAffinities, NearestNeighboursOnly) {
  // Points on a line: the 2 neighbours of point 5 are 4 and 6.
  RowMatrixXf x(10, 1);
  for (int i = 0; i < 10; ++i) x(i, 0) = static_cast<float>(i * i);
  const SparseMatrixD p = ConditionalAffinities(x, 1.5, 2, 1);
  std::vector<int> cols;
  for (SparseMatrixD::InnerIterator it(p, 5); it; ++it)
    cols.push_back(it.col());
  EXPECT_EQ(cols, (std::vector<int>{4, 6}));
}

TEST(SymmetrizeAffinities, SymmetricAndNormalised) {
  const RowMatrixXf x = RandomData(30, 3, 5);
  const SparseMatrixD joint =
      SymmetrizeAffinities(ConditionalAffinities(x, 5, 10, 1));
  const RowMatrixXd dense(joint);
  EXPECT_NEAR(dense.sum(), 1.0, 1e-12);
  EXPECT_LT((dense - dense.transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

// Runs Tsne and returns the InputError message ("" if none).
std::string ErrorOf(const RowMatrixXf& x, const TsneOptions& options) {
  try {
    Tsne(x, options, "in.h5");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Tsne, RejectsBadInput) {
  TsneOptions options;
  options.perplexity = 2;
  EXPECT_EQ(ErrorOf(RandomData(3, 2, 1), options),
            "in.h5: x: expected at least 4 points [N >= 4, d], got [3, 2]");
  options.perplexity = 10;
  EXPECT_EQ(ErrorOf(RandomData(10, 2, 1), options),
            "in.h5: tsne.perplexity: must be < N = 10, got 10");
  RowMatrixXf x = RandomData(20, 2, 1);
  x(7, 1) = NAN;
  options.perplexity = 5;
  EXPECT_EQ(ErrorOf(x, options),
            "in.h5: x: non-finite value nan at row 7, column 1");
  EXPECT_EQ(ErrorOf(RowMatrixXf(8, 0), options),
            "in.h5: x: expected at least 1 column, got 0");
}

TEST(TsneOptions, DefaultsPassAndEachRuleRejects) {
  EXPECT_NO_THROW(TsneOptions().Check("c.yaml"));
  auto message = [](const TsneOptions& o) -> std::string {
    try {
      o.Check("c.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  TsneOptions o;
  o.perplexity = 0;
  EXPECT_EQ(message(o), "c.yaml: tsne.perplexity: must be > 0, got 0");
  o = TsneOptions();
  o.iterations = 0;
  EXPECT_EQ(message(o), "c.yaml: tsne.iterations: must be >= 1, got 0");
  o = TsneOptions();
  o.exaggeration_iterations = 1001;
  EXPECT_EQ(message(o),
            "c.yaml: tsne.exaggeration_iterations: must be in [0, iterations "
            "= 1000], got 1001");
  o = TsneOptions();
  o.early_exaggeration = -1;
  EXPECT_EQ(message(o), "c.yaml: tsne.early_exaggeration: must be > 0, got -1");
  o = TsneOptions();
  o.theta = -0.1;
  EXPECT_EQ(message(o), "c.yaml: tsne.theta: must be >= 0, got -0.1");
  o = TsneOptions();
  o.learning_rate = INFINITY;
  EXPECT_EQ(message(o), "c.yaml: tsne.learning_rate: must be finite, got inf");
}

TEST(Tsne, HandlesDuplicatePoints) {
  // 5 distinct points, each repeated 12 times: zero distances everywhere.
  RowMatrixXf x(60, 3);
  for (int i = 0; i < 60; ++i) {
    for (int c = 0; c < 3; ++c) x(i, c) = static_cast<float>((i % 5) * (c + 1));
  }
  for (int exact_below : {2000, 0}) {
    TsneOptions options = FastOptions();
    options.perplexity = 8;
    options.exact_below = exact_below;
    const RowMatrixXf y = Tsne(x, options);
    EXPECT_TRUE(y.allFinite()) << exact_below;
  }
}

TEST(Tsne, AutoLearningRateRuns) {
  std::vector<int> label;
  const RowMatrixXf x = Blobs(3, 20, 4, &label);
  TsneOptions options = FastOptions();
  options.perplexity = 10;
  options.learning_rate = kAutoLearningRate;
  EXPECT_TRUE(Tsne(x, options).allFinite());
}

// Timings for the report: --gtest_also_run_disabled_tests to run.
TEST(TsneBenchmark, DISABLED_Timings) {
  auto time = [](int n, int exact_below) {
    const RowMatrixXf x = RandomData(n, 24, 1);
    TsneOptions options;
    options.exact_below = exact_below;
    const auto t0 = std::chrono::steady_clock::now();
    const RowMatrixXf y = Tsne(x, options);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    std::printf("N = %d, %s: %.2f s\n", n, n < exact_below ? "exact" : "BH", s);
    EXPECT_TRUE(y.allFinite());
  };
  time(1000, 2000);
  time(1000, 0);
  time(5600, 0);
  time(5600, 10000);
}

}  // namespace
}  // namespace comand::tsne
