#include "stages/matching/exact_knn.h"

#include <algorithm>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/stages/matching/latent_data.h"

namespace comand::matching {
namespace {

using testing::Blobs;
using testing::QueriesNear;

// The reference: every distance in double, sorted by (distance, index).
std::vector<int64_t> NaiveKNearest(const RowMatrixXf& db,
                                   const RowMatrixXf& q,
                                   int k) {
  std::vector<int64_t> out;
  const int d = static_cast<int>(db.cols());
  for (Eigen::Index j = 0; j < q.rows(); ++j) {
    std::vector<std::pair<double, int64_t>> all(db.rows());
    for (Eigen::Index i = 0; i < db.rows(); ++i) {
      double acc = 0.0;
      for (int c = 0; c < d; ++c) {
        const double t = static_cast<double>(q(j, c)) - db(i, c);
        acc += t * t;
      }
      all[i] = {acc, i};
    }
    std::partial_sort(all.begin(), all.begin() + k, all.end());
    for (int r = 0; r < k; ++r) out.push_back(all[r].second);
  }
  return out;
}

TEST(ExactIndex, MatchesNaiveDoubleLoop) {
  const RowMatrixXf db = Blobs(5000, 24, 40, 0.4, 1);
  const RowMatrixXf q = QueriesNear(db, 150, 0.3, 2);
  const ExactIndex index(db);
  for (int k : {1, 5}) {
    const Neighbours nn = index.Search(q, k, 2);
    EXPECT_EQ(nn.rows(), q.rows());
    EXPECT_EQ(nn.indices, NaiveKNearest(db, q, k)) << "k = " << k;
    for (int64_t j = 0; j < nn.rows(); ++j) {
      for (int r = 0; r + 1 < k; ++r)
        EXPECT_LE(nn.distance(j, r), nn.distance(j, r + 1));
      EXPECT_DOUBLE_EQ(nn.distance(j, 0),
                       SquaredDistanceF64(
                           q.row(j).data(), db.row(nn.index(j, 0)).data(), 24));
    }
  }
}

TEST(ExactIndex, TiesGoToLowestIndex) {
  // Copies of one row at indices spread over several GEMM chunks, and two
  // rows at exactly the same distance on either side of the query.
  RowMatrixXf db = Blobs(7000, 24, 10, 0.5, 3);
  const std::vector<int64_t> copies = {6500, 90, 4100, 2047, 2048};
  for (int64_t i : copies) db.row(i) = db.row(6999);
  const ExactIndex index(db);
  RowMatrixXf q = db.row(6999);
  const Neighbours nn = index.Search(q, 7, 1);
  const std::vector<int64_t> expected = {90, 2047, 2048, 4100, 6500, 6999};
  for (int r = 0; r < 6; ++r) {
    EXPECT_EQ(nn.index(0, r), expected[r]) << "rank " << r;
    EXPECT_EQ(nn.distance(0, r), 0.0);
  }
  RowMatrixXf sym = RowMatrixXf::Zero(3000, 4);
  sym.array() += 50.0f;  // everything else is far
  sym.row(2500) << 1, 0, 0, 0;
  sym.row(700) << -1, 0, 0, 0;
  sym.row(1900) << 0, 1, 0, 0;
  const ExactIndex sym_index(sym);
  const Neighbours t = sym_index.Search(RowMatrixXf::Zero(1, 4), 3, 2);
  EXPECT_EQ(t.indices, (std::vector<int64_t>{700, 1900, 2500}));
}

TEST(ExactIndex, NearTiesDecidedInDouble) {
  // Far from the origin the float expansion |q|^2 - 2q.d + |d|^2 loses the
  // difference between candidates; the double check must not.
  const int n = 4000, d = 8;
  RowMatrixXf db = RowMatrixXf::Constant(n, d, 300.0f);
  std::mt19937_64 rng(5);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j)
      db(i, j) += static_cast<float>(1e-3 * testing::Normal(&rng));
  RowMatrixXf q = RowMatrixXf::Constant(20, d, 300.0f);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < d; ++j)
      q(i, j) += static_cast<float>(1e-3 * testing::Normal(&rng));
  const ExactIndex index(db);
  EXPECT_EQ(index.Search(q, 3, 2).indices, NaiveKNearest(db, q, 3));
}

TEST(ExactIndex, SameForOneAndTwoThreads) {
  const RowMatrixXf db = Blobs(3000, 24, 20, 0.5, 7);
  const RowMatrixXf q = QueriesNear(db, 333, 0.5, 8);
  const ExactIndex index(db);
  const Neighbours a = index.Search(q, 4, 1);
  const Neighbours b = index.Search(q, 4, 2);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.distances, b.distances);
}

TEST(SortByDistanceThenIndex, Nominal) {
  std::vector<double> dist = {2.0, 1.0, 2.0, 1.0};
  std::vector<int64_t> idx = {9, 8, 3, 12};
  SortByDistanceThenIndex(dist.data(), idx.data(), 4);
  EXPECT_EQ(idx, (std::vector<int64_t>{8, 12, 3, 9}));
  EXPECT_EQ(dist, (std::vector<double>{1.0, 1.0, 2.0, 2.0}));
}

}  // namespace
}  // namespace comand::matching
