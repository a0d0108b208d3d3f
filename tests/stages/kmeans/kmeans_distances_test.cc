#include "stages/kmeans/kmeans_distances.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace comand::clusters {
namespace {

// Uniform floats in [lo, hi) from a portable generator.
RowMatrixXf Uniform(int rows, int cols, float lo, float hi, uint64_t seed) {
  std::mt19937_64 rng(seed);
  RowMatrixXf x(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      x(i, j) = static_cast<float>(lo + (hi - lo) * u);
    }
  }
  return x;
}

// Bit equality of two floats (EXPECT_EQ would also accept +0 == -0).
bool SameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

TEST(PointBlocks, LayoutAndZeroPadding) {
  // 37 x 5: three blocks, the last with 5 rows and 11 padding lanes.
  const RowMatrixXf x = Uniform(37, 5, -1.f, 1.f, 1);
  const PointBlocks blocks(x, 2);
  ASSERT_EQ(blocks.rows(), 37);
  ASSERT_EQ(blocks.cols(), 5);
  ASSERT_EQ(blocks.num_blocks(), 3);
  for (int64_t i = 0; i < 48; ++i) {
    for (int j = 0; j < 5; ++j) {
      const float v = blocks.block(i / kLanes)[j * kLanes + i % kLanes];
      EXPECT_EQ(v, i < 37 ? x(i, j) : 0.f) << i << ", " << j;
    }
  }
  // Row-major source: element (0, 1) is data()[1], and lands in lane 0.
  EXPECT_EQ(blocks.block(0)[1 * kLanes + 0], x.data()[1]);
}

TEST(GatherBlock, RowsIntoLanes) {
  const RowMatrixXf x = Uniform(20, 3, 0.f, 1.f, 2);
  const int64_t idx[] = {19, 4, 4, 0};
  std::vector<float> block;
  GatherBlock(x, idx, 4, &block);
  ASSERT_EQ(block.size(), 3u * kLanes);
  for (int j = 0; j < 3; ++j) {
    for (int q = 0; q < kLanes; ++q) {
      EXPECT_EQ(block[j * kLanes + q], q < 4 ? x(idx[q], j) : 0.f);
    }
  }
}

// Every (d, k) shape of the tiles and remainders against the scalar
// reference, bit for bit.
TEST(BlockDistances, SameBitsAsSquaredDistance) {
  for (const int d : {1, 3, 8, 24, 29}) {
    const RowMatrixXf x = Uniform(40, d, -3.f, 3.f, 10 + d);
    const PointBlocks blocks(x, 1);
    for (const int k : {1, 2, 4, 5, 6, 11, 30}) {
      const RowMatrixXf c = Uniform(k, d, -3.f, 3.f, 100 + k);
      std::vector<float> out(static_cast<size_t>(k) * kLanes);
      for (int64_t b = 0; b < blocks.num_blocks(); ++b) {
        BlockDistances(blocks.block(b), d, c.data(), k, out.data());
        for (int64_t i = b * kLanes;
             i < std::min<int64_t>(40, (b + 1) * kLanes);
             ++i) {
          for (int j = 0; j < k; ++j) {
            const float ref =
                SquaredDistance(x.row(i).data(), c.row(j).data(), d);
            EXPECT_TRUE(SameBits(out[j * kLanes + i % kLanes], ref))
                << "d " << d << " k " << k << " point " << i << " centre " << j;
          }
        }
      }
    }
  }
}

// Direct differences stay accurate far from the origin, where the expansion
// |x|^2 - 2 x.c + |c|^2 in float would lose every digit.
TEST(BlockDistances, AccurateFarFromTheOrigin) {
  const int d = 24, k = 7;
  RowMatrixXf x = Uniform(32, d, -0.5f, 0.5f, 3);
  RowMatrixXf c = Uniform(k, d, -0.5f, 0.5f, 4);
  x.array() += 1e4f;
  c.array() += 1e4f;
  const PointBlocks blocks(x, 1);
  std::vector<float> out(k * kLanes);
  for (int64_t b = 0; b < blocks.num_blocks(); ++b) {
    BlockDistances(blocks.block(b), d, c.data(), k, out.data());
    for (int p = 0; p < kLanes; ++p) {
      for (int j = 0; j < k; ++j) {
        const double ref =
            (x.row(b * kLanes + p).cast<double>() - c.row(j).cast<double>())
                .squaredNorm();
        // Only the float rounding of the inputs near 1e4 (ulp 1e-3) and of
        // the 24 terms remains.
        EXPECT_NEAR(out[j * kLanes + p], ref, 1e-2 + 1e-5 * ref);
      }
    }
  }
}

TEST(BlockNearestTwo, MatchesScalarArgminWithTies) {
  const int d = 6;
  const RowMatrixXf x = Uniform(16, d, -1.f, 1.f, 5);
  RowMatrixXf c = Uniform(9, d, -1.f, 1.f, 6);
  c.row(7) = c.row(2);  // a tie: the lower index wins, second == best
  c.row(4) = x.row(3);  // an exact hit
  const PointBlocks blocks(x, 1);
  BlockNearest nearest;
  BlockNearestTwo(blocks.block(0), d, c.data(), 9, &nearest);
  for (int p = 0; p < kLanes; ++p) {
    float best = std::numeric_limits<float>::infinity(), second = best;
    int32_t label = 0;
    for (int j = 0; j < 9; ++j) {
      const float dj = SquaredDistance(x.row(p).data(), c.row(j).data(), d);
      if (dj < best) {
        second = best;
        best = dj;
        label = j;
      } else if (dj < second) {
        second = dj;
      }
    }
    EXPECT_EQ(nearest.label[p], label) << p;
    EXPECT_TRUE(SameBits(nearest.best[p], best)) << p;
    EXPECT_TRUE(SameBits(nearest.second[p], second)) << p;
  }
  EXPECT_EQ(nearest.label[3], 4);
  EXPECT_EQ(nearest.best[3], 0.f);
  // One centre: no second.
  BlockNearestTwo(blocks.block(0), d, c.data(), 1, &nearest);
  EXPECT_EQ(nearest.label[0], 0);
  EXPECT_EQ(nearest.second[0], std::numeric_limits<float>::infinity());
}

TEST(BlockCandidatePotentials, MinimaAndLaneSums) {
  const int d = 24, t = 5;
  const RowMatrixXf x = Uniform(16, d, -2.f, 2.f, 7);
  const RowMatrixXf cand = Uniform(t, d, -2.f, 2.f, 8);
  const PointBlocks blocks(x, 1);
  std::vector<float> closest(kLanes);
  // Distances are about 64: some candidates win, some do not.
  for (int p = 0; p < kLanes; ++p) closest[p] = 40.f + 4.f * p;
  // Two calls accumulate: pot = 2 * min (exact in double).
  std::vector<double> pot(t * kLanes, 0.0);
  std::vector<float> mins(t * kLanes);
  for (int call = 0; call < 2; ++call) {
    BlockCandidatePotentials(blocks.block(0),
                             d,
                             cand.data(),
                             t,
                             closest.data(),
                             mins.data(),
                             pot.data());
  }
  int improved = 0;
  for (int c = 0; c < t; ++c) {
    for (int p = 0; p < kLanes; ++p) {
      const float dd = SquaredDistance(x.row(p).data(), cand.row(c).data(), d);
      EXPECT_EQ(mins[c * kLanes + p], std::min(closest[p], dd));
      EXPECT_EQ(pot[c * kLanes + p],
                2.0 * static_cast<double>(std::min(closest[p], dd)));
      improved += dd < closest[p];
    }
  }
  EXPECT_GT(improved, 0);
  EXPECT_LT(improved, t * kLanes);
  std::vector<float> updated = closest;
  BlockMinDistance(blocks.block(0), d, cand.row(2).data(), updated.data());
  for (int p = 0; p < kLanes; ++p) {
    EXPECT_EQ(2.0 * updated[p], pot[2 * kLanes + p]);
  }
}

}  // namespace
}  // namespace comand::clusters
