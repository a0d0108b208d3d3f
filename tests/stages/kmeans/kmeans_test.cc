#include "stages/kmeans/kmeans.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/config.h"
#include "pipeline/core/error.h"
#include "stages/kmeans/label_metrics.h"

namespace comand::clusters {
namespace {

// Standard normal from a portable generator (Box-Muller on 53-bit uniforms).
double Normal(std::mt19937_64* rng) {
  const double u1 = ((*rng)() >> 11) * 0x1.0p-53 + 0x1.0p-54;
  const double u2 = ((*rng)() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// `blobs` isotropic Gaussian blobs in d dimensions, centres on a grid of
// spacing `spread`, `per_blob` points each; *truth gets the blob ids.
RowMatrixXf Blobs(int blobs,
                  int per_blob,
                  int d,
                  double spread,
                  double sigma,
                  uint64_t seed,
                  std::vector<int32_t>* truth) {
  std::mt19937_64 rng(seed);
  RowMatrixXf x(blobs * per_blob, d);
  truth->clear();
  for (int b = 0; b < blobs; ++b) {
    for (int p = 0; p < per_blob; ++p) {
      const int i = b * per_blob + p;
      for (int j = 0; j < d; ++j) {
        const double centre = (j == b % d ? spread : 0.0) * (1 + b / d);
        x(i, j) = static_cast<float>(centre + sigma * Normal(&rng));
      }
      truth->push_back(b);
    }
  }
  return x;
}

// Plain Lloyd with the same distances, float64 sums and stopping rule as the
// library, without Hamerly's bounds (no empty-cluster handling needed here).
KMeansResult PlainLloyd(const RowMatrixXf& x,
                        RowMatrixXf c,
                        int max_iter,
                        double tol) {
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols()), k = static_cast<int>(c.rows());
  Eigen::MatrixXd xd = x.cast<double>();
  double var = 0.0;
  for (int j = 0; j < d; ++j) {
    var += (xd.col(j).array() - xd.col(j).mean()).square().mean();
  }
  tol *= var / d;
  std::vector<int32_t> labels(n, -1), old(n, -1);
  auto assign = [&]() {
    for (int64_t i = 0; i < n; ++i) {
      float best = INFINITY;
      for (int j = 0; j < k; ++j) {
        const float dj = SquaredDistance(x.row(i).data(), c.row(j).data(), d);
        if (dj < best) {
          best = dj;
          labels[i] = j;
        }
      }
    }
  };
  bool strict = false;
  int it = 0;
  while (it < max_iter) {
    assign();
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, d);
    std::vector<int64_t> counts(k, 0);
    for (int64_t i = 0; i < n; ++i) {
      sums.row(labels[i]) += xd.row(i);
      ++counts[labels[i]];
    }
    double shift = 0.0;
    for (int j = 0; j < k; ++j) {
      if (counts[j] == 0) continue;
      const Eigen::RowVectorXf cj = (sums.row(j) / counts[j]).cast<float>();
      shift += (cj.cast<double>() - c.row(j).cast<double>()).squaredNorm();
      c.row(j) = cj;
    }
    ++it;
    if (labels == old) {
      strict = true;
      break;
    }
    if (shift <= tol) break;
    old = labels;
  }
  if (!strict) assign();
  KMeansResult r;
  r.centroids = c;
  r.assignment = labels;
  r.iterations = it;
  return r;
}

TEST(KMeans, RecoversSeparableBlobs) {
  std::vector<int32_t> truth;
  const RowMatrixXf x = Blobs(6, 150, 3, 10.0, 0.4, 1, &truth);
  KMeansOptions options;
  options.k = 6;
  const KMeansResult r = KMeans(x, options);
  EXPECT_EQ(AdjustedRandIndex(r.assignment, truth), 1.0);
  EXPECT_EQ(r.centroids.rows(), 6);
  EXPECT_EQ(r.centroids.cols(), 3);
}

TEST(KMeans, SameBitsTwiceAndForOneAndTwoThreads) {
  std::vector<int32_t> truth;
  // Several 4096-point chunks, overlapping blobs (many iterations).
  const RowMatrixXf x = Blobs(12, 900, 5, 3.0, 1.0, 2, &truth);
  KMeansOptions options;
  options.k = 9;
  options.n_init = 3;
  options.seed = 11;
  options.threads = 1;
  const KMeansResult a = KMeans(x, options);
  const KMeansResult b = KMeans(x, options);
  options.threads = 2;
  const KMeansResult c = KMeans(x, options);
  for (const KMeansResult* r : {&b, &c}) {
    EXPECT_TRUE(r->centroids == a.centroids);
    EXPECT_EQ(r->assignment, a.assignment);
    EXPECT_EQ(r->inertia, a.inertia);
    EXPECT_EQ(r->iterations, a.iterations);
    EXPECT_EQ(r->best_init, a.best_init);
  }
  EXPECT_GT(a.iterations, 2);
  // One restart: the two threads share the points instead of the restarts.
  options.n_init = 1;
  const KMeansResult one = KMeans(x, options);
  options.threads = 1;
  const KMeansResult one_serial = KMeans(x, options);
  EXPECT_TRUE(one.centroids == one_serial.centroids);
  EXPECT_EQ(one.assignment, one_serial.assignment);
  EXPECT_EQ(one.inertia, one_serial.inertia);
}

TEST(KMeans, InertiaEqualsRecomputedSum) {
  std::vector<int32_t> truth;
  const RowMatrixXf x = Blobs(8, 300, 4, 4.0, 1.0, 3, &truth);
  KMeansOptions options;
  options.k = 8;
  options.n_init = 2;
  const KMeansResult r = KMeans(x, options);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    sum += (x.row(i).cast<double>() -
            r.centroids.row(r.assignment[i]).cast<double>())
               .squaredNorm();
  }
  EXPECT_NEAR(r.inertia, sum, 1e-6 * sum);
  // Every point sits at its nearest centroid.
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::Index best = 0;
    (r.centroids.rowwise() - x.row(i)).rowwise().squaredNorm().minCoeff(&best);
    const float d_best = (r.centroids.row(best) - x.row(i)).squaredNorm();
    const float d_own =
        (r.centroids.row(r.assignment[i]) - x.row(i)).squaredNorm();
    EXPECT_LE(d_own, d_best * (1 + 1e-5f) + 1e-6f);
  }
}

TEST(KMeans, HamerlyMatchesPlainLloyd) {
  std::vector<int32_t> truth;
  const RowMatrixXf x = Blobs(15, 400, 6, 2.5, 1.0, 4, &truth);
  for (const double tol : {1e-4, 0.0}) {
    KMeansOptions options;
    options.tol = tol;
    options.threads = 2;
    const RowMatrixXf init = KMeansPlusPlus(x, 12, 5, 2);
    const KMeansResult fast = LloydFromCentroids(x, init, options);
    const KMeansResult plain = PlainLloyd(x, init, options.max_iter, tol);
    EXPECT_EQ(fast.assignment, plain.assignment) << "tol " << tol;
    EXPECT_EQ(fast.iterations, plain.iterations) << "tol " << tol;
    EXPECT_TRUE(fast.centroids == plain.centroids) << "tol " << tol;
    EXPECT_GT(fast.iterations, 5);
  }
}

// The same on points far from the origin (|x| ~ 1e3, spread ~ 1): direct
// differences keep the distances accurate, so the bounds stay valid.
TEST(KMeans, HamerlyMatchesPlainLloydFarFromTheOrigin) {
  std::vector<int32_t> truth;
  RowMatrixXf x = Blobs(10, 300, 4, 2.5, 1.0, 6, &truth);
  x.array() += 1000.f;
  KMeansOptions options;
  options.threads = 2;
  const RowMatrixXf init = KMeansPlusPlus(x, 8, 7, 2);
  const KMeansResult fast = LloydFromCentroids(x, init, options);
  const KMeansResult plain = PlainLloyd(x, init, options.max_iter, options.tol);
  EXPECT_EQ(fast.assignment, plain.assignment);
  EXPECT_EQ(fast.iterations, plain.iterations);
  EXPECT_TRUE(fast.centroids == plain.centroids);
  EXPECT_GT(fast.iterations, 3);
}

// Seeding and the first (blocked, full) assignment alone, on a size that is
// neither a multiple of the 16-point blocks nor of the 4096-point chunks.
TEST(KMeansPlusPlus, SameBitsForOneAndTwoThreads) {
  std::vector<int32_t> truth;
  const RowMatrixXf x = Blobs(7, 1286, 5, 3.0, 1.0, 8, &truth);  // 9002 rows
  const RowMatrixXf a = KMeansPlusPlus(x, 11, 3, 1);
  const RowMatrixXf b = KMeansPlusPlus(x, 11, 3, 2);
  EXPECT_TRUE(a == b);
  // The centres are distinct rows of x.
  for (int i = 0; i < 11; ++i) {
    for (int j = i + 1; j < 11; ++j) EXPECT_FALSE(a.row(i) == a.row(j));
  }
  KMeansOptions options;
  options.max_iter = 1;
  options.threads = 1;
  const KMeansResult one = LloydFromCentroids(x, a, options);
  options.threads = 2;
  const KMeansResult two = LloydFromCentroids(x, a, options);
  EXPECT_EQ(one.assignment, two.assignment);
  EXPECT_TRUE(one.centroids == two.centroids);
  EXPECT_EQ(one.inertia, two.inertia);
  const KMeansResult plain = PlainLloyd(x, a, 1, options.tol);
  EXPECT_EQ(one.assignment, plain.assignment);
}

TEST(KMeans, HandlesMoreClustersThanDistinctPoints) {
  RowMatrixXf x(40, 2);
  for (int i = 0; i < 40; ++i) {
    x(i, 0) = static_cast<float>(i % 4);
    x(i, 1) = static_cast<float>((i % 4) * (i % 4));
  }
  KMeansOptions options;
  options.k = 7;
  options.n_init = 3;
  const KMeansResult r = KMeans(x, options);
  EXPECT_EQ(r.inertia, 0.0);
  ASSERT_EQ(r.assignment.size(), 40u);
  for (const int32_t a : r.assignment) {
    EXPECT_GE(a, 0);
    EXPECT_LT(a, 7);
  }
  EXPECT_TRUE(r.centroids.allFinite());
}

TEST(KMeans, ThrowsOnFewerRowsThanClusters) {
  KMeansOptions options;
  options.k = 5;
  EXPECT_THROW(KMeans(RowMatrixXf::Zero(4, 3), options), InputError);
}

TEST(KMeansOptions, DefaultsPass) {
  const Config config = Config::FromString("test.yaml", "clusters:\n  k: 12\n");
  const KMeansOptions options = ReadKMeansOptions(config.Section("clusters"));
  EXPECT_EQ(options.k, 12);
  EXPECT_EQ(options.n_init, 10);
  EXPECT_NO_THROW(
      KMeansOptions().Check(ConfigNode::Detached("code", "clusters")));
}

TEST(KMeansOptions, RejectsEachBadValue) {
  const char* cases[][2] = {{"k: 1", "clusters.k"},
                            {"n_init: 0", "clusters.n_init"},
                            {"max_iter: 0", "clusters.max_iter"},
                            {"tol: -1", "clusters.tol"}};
  for (const auto& c : cases) {
    const Config config =
        Config::FromString("test.yaml", std::string("clusters:\n  ") + c[0]);
    try {
      ReadKMeansOptions(config.Section("clusters"));
      ADD_FAILURE() << c[0] << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c[1]), std::string::npos)
          << e.what();
    }
  }
}

TEST(ZScore, Nominal) {
  RowMatrixXf x(4, 2);
  x << 1, 5, 2, 5, 3, 5, 4, 5;
  const ZScoreStats s = ZScore(&x);
  EXPECT_DOUBLE_EQ(s.mean[0], 2.5);
  EXPECT_DOUBLE_EQ(s.std[0], std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.std[1], 1e-12);
  EXPECT_NEAR(x(0, 0), -1.5 / std::sqrt(1.25), 1e-6);
  EXPECT_EQ(x(2, 1), 0.0f);
}

}  // namespace
}  // namespace comand::clusters
