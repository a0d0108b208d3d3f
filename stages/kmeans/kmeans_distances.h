#pragma once
// Blocked squared Euclidean distances for k-means (kmeans.h).
//
// The points are stored transposed in blocks of kLanes = 16 rows, so one
// SIMD register holds one coordinate of 8 points and a kernel computes the
// distances of 16 points to a tile of centres without horizontal sums. The
// differences are taken directly, (x_j - c_j)^2, never through the expansion
// |x|^2 - 2 x.c + |c|^2, which cancels catastrophically for points near a
// centre far from the origin.
//
// Every distance has one definition, SquaredDistance below: float, term by
// term in dimension order, a multiply and an add (no fused multiply-add). The
// kernels reproduce it bit for bit on every instruction set they are built
// for (the scalar reference, SSE2 and AVX2 clones), so results do not depend
// on the CPU, on the blocking or on the thread count.

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::clusters {

// Points per block: two 8-float registers.
constexpr int kLanes = 16;

// Squared Euclidean distance of two float rows of length d:
//   acc = 0; for j in [0, d): t = a[j] - b[j]; acc = acc + t * t.
// The reference that all the blocked kernels below reproduce exactly.
inline float SquaredDistance(const float* a, const float* b, int d) {
  float acc = 0.f;
  for (int j = 0; j < d; ++j) {
    const float t = a[j] - b[j];
    const float t2 = t * t;  // two statements: never contracted to an FMA
    acc = acc + t2;
  }
  return acc;
}

// The rows of x ([N, d] f32) transposed into blocks of kLanes rows: value
// (i, j) lives at data()[(i / kLanes) * d * kLanes + j * kLanes + i % kLanes].
// The rows past N in the last block are zero. Owns its copy of the data.
class PointBlocks {
 public:
  // Copies x; `threads` share the copying (0: all cores).
  PointBlocks(const RowMatrixXf& x, int threads);
  int64_t rows() const { return rows_; }
  int cols() const { return cols_; }
  int64_t num_blocks() const { return (rows_ + kLanes - 1) / kLanes; }
  // Block b: [d][kLanes] f32.
  const float* block(int64_t b) const {
    return data_.data() + b * cols_ * kLanes;
  }

 private:
  int64_t rows_ = 0;
  int cols_ = 0;
  std::vector<float> data_;
};

// Writes rows idx[0, m) of x (m <= kLanes) into *block ([d][kLanes] f32,
// resized), lane q holding row idx[q]; lanes past m are zero.
void GatherBlock(const RowMatrixXf& x,
                 const int64_t* idx,
                 int m,
                 std::vector<float>* block);

// out[c * kLanes + p] = SquaredDistance(point p of block, centre c) for
// c in [0, k). block: [d][kLanes] f32; centres: [k, d] row-major f32;
// out: [k][kLanes] f32.
void BlockDistances(
    const float* block, int d, const float* centres, int k, float* out);

// Nearest and second-nearest centre of each point of a block, by the
// distances of BlockDistances: label[p] is the lowest index among the
// nearest, best[p] its squared distance, second[p] the smallest squared
// distance to any other index (+inf when k == 1).
struct BlockNearest {
  float best[kLanes];
  float second[kLanes];
  int32_t label[kLanes];
};
void BlockNearestTwo(
    const float* block, int d, const float* centres, int k, BlockNearest* out);

// k-means++ candidates on a block: for each candidate t in
// [0, num_candidates) and lane p,
//   v = min(closest[p], d(point p, candidate t)),
//   mins[t * kLanes + p] = v,  pot[t * kLanes + p] += double(v).
// candidates: [num_candidates, d] row-major f32; closest: [kLanes] f32.
void BlockCandidatePotentials(const float* block,
                              int d,
                              const float* candidates,
                              int num_candidates,
                              const float* closest,
                              float* mins,
                              double* pot);

// closest[p] = min(closest[p], d(point p, centre)) for the kLanes lanes of
// a block; centre: [d] f32.
void BlockMinDistance(const float* block,
                      int d,
                      const float* centre,
                      float* closest);

}  // namespace comand::clusters
