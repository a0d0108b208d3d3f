#include "stages/matching/latent_matcher.h"

#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "tests/stages/matching/latent_data.h"
#include "tests/testing/test_util.h"

namespace comand::matching {
namespace {

using testing::Blobs;
using testing::QueriesNear;

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

MatchOptions Options(bool exact, int checks = 1024, int k = 5) {
  MatchOptions o;
  o.exact = exact;
  o.checks = checks;
  o.k = k;
  return o;
}

std::vector<uint64_t> Keys(int64_t n, uint64_t first = 0) {
  std::vector<uint64_t> keys(n);
  for (int64_t i = 0; i < n; ++i) keys[i] = first + i;
  return keys;
}

TEST(LatentMatcher, FlannRecallAgainstExact) {
  // 50k clustered latents of 24 dims, queries near the data (models.md §5).
  // Wide, overlapping blobs: each query's neighbourhood is crowded.
  const RowMatrixXf db = Blobs(50000, 24, 100, 0.6, 11);
  const RowMatrixXf q = QueriesNear(db, 2000, 0.5, 12);
  const LatentMatcher flann(db, Options(false), 1);
  const LatentMatcher exact(db, Options(true), 1);
  const std::vector<int64_t> a = flann.Nearest(q, 2);
  const std::vector<int64_t> b = exact.Nearest(q, 2);
  int hits = 0;
  for (size_t j = 0; j < a.size(); ++j) hits += a[j] == b[j];
  const double recall = static_cast<double>(hits) / a.size();
  EXPECT_GE(recall, 0.99);
  RecordProperty("recall_at_1", std::to_string(recall));
}

TEST(LatentMatcher, ExactModeIsNearestByDouble) {
  const RowMatrixXf db = Blobs(3000, 24, 30, 0.5, 13);
  const RowMatrixXf q = QueriesNear(db, 100, 0.5, 14);
  const LatentMatcher m(db, Options(true), 0);
  const std::vector<int64_t> nn = m.Nearest(q, 1);
  for (Eigen::Index j = 0; j < q.rows(); ++j) {
    int64_t best = 0;
    double best_d = 1e300;
    for (Eigen::Index i = 0; i < db.rows(); ++i) {
      const double d =
          SquaredDistanceF64(q.row(j).data(), db.row(i).data(), 24);
      if (d < best_d) best_d = d, best = i;
    }
    EXPECT_EQ(nn[j], best);
  }
  EXPECT_EQ(m.Gather(nn).row(3), db.row(nn[3]));
}

TEST(LatentMatcher, SameSeedSameIndex) {
  // A tiny check budget makes the results depend on every split.
  const RowMatrixXf db = Blobs(20000, 24, 100, 0.5, 15);
  const RowMatrixXf q = QueriesNear(db, 500, 0.5, 16);
  const MatchOptions o = Options(false, 4);
  const Neighbours a = LatentMatcher(db, o, 42).KNearest(q, 3, 2);
  const Neighbours b = LatentMatcher(db, o, 42).KNearest(q, 3, 2);
  const Neighbours c = LatentMatcher(db, o, 43).KNearest(q, 3, 2);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.distances, b.distances);
  EXPECT_NE(a.indices, c.indices);  // the seed reaches the trees
}

TEST(LatentMatcher, SameForOneAndTwoThreads) {
  const RowMatrixXf db = Blobs(20000, 24, 100, 0.5, 17);
  const RowMatrixXf q = QueriesNear(db, 300, 0.5, 18);
  for (bool exact : {false, true}) {
    const LatentMatcher m(db, Options(exact, 64), 3);
    EXPECT_EQ(m.KNearest(q, 5, 1).indices, m.KNearest(q, 5, 2).indices);
    EXPECT_EQ(m.StochasticMatch(q, Keys(300), 9, 1),
              m.StochasticMatch(q, Keys(300), 9, 2));
  }
}

TEST(LatentMatcher, FlannNeighboursRankedByExactDistance) {
  const RowMatrixXf db = Blobs(8000, 24, 40, 0.5, 29);
  const RowMatrixXf q = QueriesNear(db, 100, 0.5, 30);
  const LatentMatcher m(db, Options(false, 32), 2);
  const Neighbours nn = m.KNearest(q, 6, 2);
  for (int64_t j = 0; j < nn.rows(); ++j) {
    for (int r = 0; r < 6; ++r) {
      EXPECT_EQ(nn.distance(j, r),
                SquaredDistanceF64(
                    q.row(j).data(), db.row(nn.index(j, r)).data(), 24));
      if (r > 0) {
        EXPECT_LE(nn.distance(j, r - 1), nn.distance(j, r));
      }
    }
  }
}

TEST(LatentMatcher, SaveLoadRoundTrip) {
  const std::string dir = comand::testing::TestDir();
  const RowMatrixXf db = Blobs(10000, 24, 60, 0.5, 19);
  const RowMatrixXf q = QueriesNear(db, 400, 0.5, 20);
  for (bool exact : {false, true}) {
    const MatchOptions o = Options(exact, 8, 3);
    const LatentMatcher m(db, o, 77);
    const std::string path = dir + (exact ? "/exact.h5" : "/flann.h5");
    m.Save(path);
    const LatentMatcher loaded = LatentMatcher::Load(path);
    EXPECT_EQ(loaded.size(), 10000);
    EXPECT_EQ(loaded.dim(), 24);
    EXPECT_EQ(loaded.seed(), 77u);
    EXPECT_EQ(loaded.options().trees, o.trees);
    EXPECT_EQ(loaded.options().checks, 8);
    EXPECT_EQ(loaded.options().exact, exact);
    EXPECT_EQ(loaded.options().k, 3);
    EXPECT_EQ(loaded.database(), db);
    EXPECT_EQ(loaded.KNearest(q, 4, 2).indices, m.KNearest(q, 4, 2).indices);
    EXPECT_EQ(loaded.StochasticMatch(q, Keys(400), 5, 2),
              m.StochasticMatch(q, Keys(400), 5, 2));
    // A second, independent build saves the same bytes.
    const std::string again = dir + "/again.h5";
    LatentMatcher(db, o, 77).Save(again);
    EXPECT_EQ(FileBytes(again), FileBytes(path));
  }
}

TEST(LatentMatcher, LoadRejectsAnotherIndex) {
  const std::string dir = comand::testing::TestDir();
  const RowMatrixXf db = Blobs(2000, 24, 20, 0.5, 21);
  const std::string path = dir + "/bad.h5";
  {
    Hdf5Writer w(path);
    w.WriteMatrix("/database", db);
    w.WriteVector("/flann_probe", std::vector<int64_t>(64, 0));
    for (const char* key : {"trees", "checks", "k", "seed"})
      w.SetAttribute("/", key, "4");
    w.SetAttribute("/", "exact", "0");
    w.SetAttribute("/", "format", "comand.latent_matcher.v1");
    w.Commit();
  }
  try {
    LatentMatcher::Load(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.field(), "/flann_probe");
  }
  {
    Hdf5Writer w(path);
    w.WriteMatrix("/database", db);
    w.SetAttribute("/", "format", "something else");
    w.Commit();
  }
  EXPECT_THROW(LatentMatcher::Load(path), InputError);
  EXPECT_THROW(LatentMatcher::Load(dir + "/missing.h5"), InputError);
}

TEST(LatentMatcher, StochasticDrawsAmongKNearest) {
  const RowMatrixXf db = Blobs(5000, 24, 30, 0.5, 23);
  const LatentMatcher m(db, Options(true, 1024, 5), 0);
  // One query repeated: each key draws one of the same 5 neighbours.
  const int n = 5000;
  const RowMatrixXf q = db.row(123).replicate(n, 1);
  const Neighbours nn = m.KNearest(q.topRows(1), 5, 1);
  const std::vector<int64_t> top(nn.indices.begin(), nn.indices.end());
  const std::vector<int64_t> draws = m.StochasticMatch(q, Keys(n, 1000), 7, 2);
  std::vector<int> counts(5, 0);
  for (int64_t d : draws) {
    const auto it = std::find(top.begin(), top.end(), d);
    ASSERT_NE(it, top.end()) << d;
    ++counts[it - top.begin()];
  }
  for (int c : counts) {  // expected 1000 each; 5 sigma is about 140
    EXPECT_GT(c, 860);
    EXPECT_LT(c, 1140);
  }
  // Seeded by (seed, key) alone: the same key gives the same draw for any
  // batch; another seed gives other draws.
  const std::vector<int64_t> part =
      m.StochasticMatch(q.middleRows(10, 5), Keys(5, 1010), 7, 1);
  EXPECT_EQ(part, std::vector<int64_t>(draws.begin() + 10, draws.begin() + 15));
  EXPECT_NE(m.StochasticMatch(q, Keys(n, 1000), 8, 2), draws);
}

TEST(LatentMatcher, StochasticWithKOneIsNearest) {
  const RowMatrixXf db = Blobs(3000, 24, 30, 0.5, 25);
  const RowMatrixXf q = QueriesNear(db, 200, 0.5, 26);
  const LatentMatcher m(db, Options(false, 1024, 1), 4);
  EXPECT_EQ(m.StochasticMatch(q, Keys(200), 3, 2), m.Nearest(q, 2));
}

TEST(LatentMatcher, RejectsBadInput) {
  const RowMatrixXf db = Blobs(100, 6, 5, 0.5, 27);
  const LatentMatcher m(db, Options(true), 0);
  RowMatrixXf q = db.topRows(3);
  EXPECT_THROW(m.Nearest(RowMatrixXf::Zero(2, 5), 1), InputError);
  EXPECT_THROW(m.KNearest(q, 0, 1), InputError);
  EXPECT_THROW(m.KNearest(q, 101, 1), InputError);
  EXPECT_THROW(m.StochasticMatch(q, Keys(2), 0, 1), InputError);
  q(1, 2) = std::numeric_limits<float>::quiet_NaN();
  try {
    m.Nearest(q, 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "queries row 1");
  }
  EXPECT_THROW(LatentMatcher(RowMatrixXf(0, 6), Options(false), 0), InputError);
  RowMatrixXf bad = db;
  bad(7, 0) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(LatentMatcher(bad, Options(false), 0), InputError);
  MatchOptions o;
  o.trees = 0;
  EXPECT_THROW(LatentMatcher(db, o, 0), InputError);
}

TEST(UniformDraw, UniformAndDeterministic) {
  std::vector<int> counts(3, 0);
  for (uint64_t key = 0; key < 30000; ++key) {
    const int r = UniformDraw(99, key, 3);
    ASSERT_GE(r, 0);
    ASSERT_LT(r, 3);
    ++counts[r];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 450);  // about 5 sigma
  EXPECT_EQ(UniformDraw(5, 6, 1000), UniformDraw(5, 6, 1000));
  EXPECT_EQ(UniformDraw(5, 6, 1), 0);
  int same = 0;
  for (uint64_t key = 0; key < 1000; ++key)
    same += UniformDraw(1, key, 1000) == UniformDraw(2, key, 1000);
  EXPECT_LT(same, 10);
}

}  // namespace
}  // namespace comand::matching
