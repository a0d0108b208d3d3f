#include "stages/matching/exact_knn.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include <glog/logging.h>

#include "pipeline/core/parallel.h"

namespace comand::matching {
namespace {

// Fixed sizes: the work split depends on the data sizes alone.
constexpr int64_t kQueryBlock = 128;      // queries per task (and per GEMM)
constexpr int64_t kDatabaseChunk = 1024;  // database rows per GEMM

// Running state of one query: the k smallest screened values (a max-heap)
// and every row whose value was within the band of the k-th when seen.
struct QueryState {
  double band = 0.0;
  std::vector<float> heap;  // max-heap of the k smallest a_i so far
  std::vector<std::pair<float, int64_t>> candidates;

  double Threshold(int k) const {
    if (static_cast<int>(heap.size()) < k)
      return std::numeric_limits<double>::infinity();
    return static_cast<double>(heap.front()) + band;
  }
  void Offer(float a, int64_t i, int k) {
    candidates.emplace_back(a, i);
    if (static_cast<int>(heap.size()) < k) {
      heap.push_back(a);
      std::push_heap(heap.begin(), heap.end());
    } else if (a < heap.front()) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = a;
      std::push_heap(heap.begin(), heap.end());
    }
  }
  void Prune(int k) {
    const double t = Threshold(k);
    candidates.erase(std::remove_if(candidates.begin(),
                                    candidates.end(),
                                    [t](const std::pair<float, int64_t>& c) {
                                      return static_cast<double>(c.first) > t;
                                    }),
                     candidates.end());
  }
};

}  // namespace

double SquaredDistanceF64(const float* a, const float* b, int d) {
  double acc = 0.0;
  for (int i = 0; i < d; ++i) {
    const double t = static_cast<double>(a[i]) - static_cast<double>(b[i]);
    acc += t * t;
  }
  return acc;
}

void SortByDistanceThenIndex(double* distances, int64_t* indices, int count) {
  std::vector<std::pair<double, int64_t>> entries(count);
  for (int r = 0; r < count; ++r) entries[r] = {distances[r], indices[r]};
  std::sort(entries.begin(), entries.end());
  for (int r = 0; r < count; ++r) {
    distances[r] = entries[r].first;
    indices[r] = entries[r].second;
  }
}

ExactIndex::ExactIndex(const RowMatrixXf& database)
    : database_(database), norms_(database.rows()) {
  for (Eigen::Index i = 0; i < database.rows(); ++i) {
    const double n = database.row(i).cast<double>().squaredNorm();
    norms_[i] = static_cast<float>(n);
    max_norm_ = std::max(max_norm_, n);
  }
}

Neighbours ExactIndex::Search(const RowMatrixXf& queries,
                              int k,
                              int threads) const {
  CHECK_EQ(queries.cols(), database_.cols());
  CHECK_GE(k, 1);
  CHECK_LE(k, database_.rows());
  const int64_t num_queries = queries.rows();
  Neighbours out;
  out.k = k;
  out.indices.resize(num_queries * k);
  out.distances.resize(num_queries * k);
  const int64_t num_blocks = (num_queries + kQueryBlock - 1) / kQueryBlock;
  ParallelFor(num_blocks, threads, Schedule::kStatic, [&](int64_t b) {
    SearchBlock(queries,
                b * kQueryBlock,
                std::min(num_queries, (b + 1) * kQueryBlock),
                k,
                &out);
  });
  return out;
}

void ExactIndex::SearchBlock(const RowMatrixXf& queries,
                             int64_t first,
                             int64_t end,
                             int k,
                             Neighbours* out) const {
  const int64_t m = end - first;
  const int64_t n = database_.rows();
  const int d = static_cast<int>(database_.cols());
  // 2E of the header, with a factor 2 of margin for the double-side error.
  const double band_factor = 4.0 * (d + 6) * 0x1.0p-24;
  std::vector<QueryState> states(m);
  std::vector<float> query_norms(m);
  for (int64_t r = 0; r < m; ++r) {
    const double qn = queries.row(first + r).cast<double>().squaredNorm();
    query_norms[r] = static_cast<float>(qn);
    states[r].band = band_factor * (qn + max_norm_);
    states[r].heap.reserve(k);
  }
  RowMatrixXf dots(m, kDatabaseChunk);
  const size_t prune_at = 4 * static_cast<size_t>(k) + 1024;
  for (int64_t c0 = 0; c0 < n; c0 += kDatabaseChunk) {
    const int64_t nc = std::min(kDatabaseChunk, n - c0);
    dots.leftCols(nc).noalias() =
        queries.middleRows(first, m) * database_.middleRows(c0, nc).transpose();
    for (int64_t r = 0; r < m; ++r) {
      QueryState& s = states[r];
      const float* row = dots.data() + r * kDatabaseChunk;
      const float qn = query_norms[r];
      double threshold = s.Threshold(k);
      for (int64_t i = 0; i < nc; ++i) {
        const float a = qn + norms_[c0 + i] - 2.0f * row[i];
        if (static_cast<double>(a) > threshold) continue;
        s.Offer(a, c0 + i, k);
        threshold = s.Threshold(k);
      }
      if (s.candidates.size() > prune_at) s.Prune(k);
    }
  }
  // Exact distances of the screened rows decide.
  for (int64_t r = 0; r < m; ++r) {
    QueryState& s = states[r];
    s.Prune(k);
    const float* q = queries.row(first + r).data();
    std::vector<std::pair<double, int64_t>> exact;
    exact.reserve(s.candidates.size());
    for (const auto& c : s.candidates) {
      exact.emplace_back(
          SquaredDistanceF64(q, database_.row(c.second).data(), d), c.second);
    }
    CHECK_GE(static_cast<int>(exact.size()), k);
    std::partial_sort(exact.begin(), exact.begin() + k, exact.end());
    for (int j = 0; j < k; ++j) {
      out->distances[(first + r) * k + j] = exact[j].first;
      out->indices[(first + r) * k + j] = exact[j].second;
    }
  }
}

}  // namespace comand::matching
