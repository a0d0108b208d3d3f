#pragma once
// Exact k-nearest-neighbour search by brute force (models.md §5, exact mode).
//
// One distance defines every order: SquaredDistanceF64, the squared L2
// distance summed in double term by term in dimension order. Ties in it go to
// the lowest database index.
//
// The search screens the database with a float GEMM of the expansion
//   a_i = |q|^2 - 2 q.d_i + |d_i|^2
// in fixed chunks, then recomputes SquaredDistanceF64 for the screened
// candidates. The float value differs from the exact distance t_i by at most
// E <= (D + 6) u (|q|^2 + max_i |d_i|^2), u = 2^-24 (the dot product's error
// bound gamma_D plus the roundings of the norms and the two additions), so
// every true k-nearest neighbour has a_i <= A_k + 2E, A_k the k-th smallest
// a_i. All rows within twice that band are candidates, so the result equals
// a naive double loop over SquaredDistanceF64, ties included, whatever the
// GEMM's blocking or summation order (identical database rows can get
// different float values from the GEMM; they get the same double distance).

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::matching {

// The k nearest database rows of J queries, nearest first.
struct Neighbours {
  int k = 0;
  std::vector<int64_t> indices;   // [J * k]: indices[j * k + r], rank r of j
  std::vector<double> distances;  // [J * k] SquaredDistanceF64, same layout
  int64_t rows() const {
    return k == 0 ? 0 : static_cast<int64_t>(indices.size()) / k;
  }
  int64_t index(int64_t j, int r) const { return indices[j * k + r]; }
  double distance(int64_t j, int r) const { return distances[j * k + r]; }
};

// sum_i (double(a_i) - double(b_i))^2 over i in [0, d), in order.
double SquaredDistanceF64(const float* a, const float* b, int d);

// Sorts the `count` (distance, index) entries at `distances`/`indices` by
// distance, then index (the order of every result of this module).
void SortByDistanceThenIndex(double* distances, int64_t* indices, int count);

// Brute-force search over a borrowed database [N, D] f32 (row i = vector i);
// the database must outlive the index and must not change.
class ExactIndex {
 public:
  explicit ExactIndex(const RowMatrixXf& database);

  // The k nearest rows of each query row ([J, D] f32, finite), 1 <= k <= N.
  // Queries run in fixed blocks on `threads` threads (0: all cores); the
  // result does not depend on the thread count.
  Neighbours Search(const RowMatrixXf& queries, int k, int threads) const;

 private:
  void SearchBlock(const RowMatrixXf& queries,
                   int64_t first,
                   int64_t end,
                   int k,
                   Neighbours* out) const;

  const RowMatrixXf& database_;
  std::vector<float> norms_;  // [N] |d_i|^2 (computed in double)
  double max_norm_ = 0.0;     // max_i |d_i|^2
};

}  // namespace comand::matching
