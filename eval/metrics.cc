// R-precision, matching score, Diversity, MultiModality, replication
// summaries and the one-pass driver (evaluation.md §5.3-§5.8). FID is in
// fid.cc.

#include "eval/metrics.h"

#include <cmath>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/parallel.h"

namespace comand::eval {
namespace {

template <typename Scalar>
std::string Shape(const RowMatrix<Scalar>& m) {
  return ShapeString(
      {static_cast<int64_t>(m.rows()), static_cast<int64_t>(m.cols())});
}

// Per-block counts, merged in block order after the parallel loop.
struct BlockStats {
  std::array<int64_t, kTopK> hits{};
  double trace = 0.0;
};

template <typename Scalar>
BlockStats ScoreBlock(const RowMatrix<Scalar>& text,
                      const RowMatrix<Scalar>& motion,
                      Eigen::Index lo,
                      Eigen::Index pool) {
  using Matrix = RowMatrix<Scalar>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const auto t = text.middleRows(lo, pool);
  const auto m = motion.middleRows(lo, pool);
  // The reference's expansion, in its order: (-2 t.m + |t|^2) + |m|^2.
  const Matrix cross = Scalar(-2) * (t * m.transpose());
  const Vector tt = t.rowwise().squaredNorm();
  const Vector mm = m.rowwise().squaredNorm();
  Matrix dist(pool, pool);
  for (Eigen::Index i = 0; i < pool; ++i) {
    for (Eigen::Index j = 0; j < pool; ++j) {
      dist(i, j) = std::sqrt((cross(i, j) + tt[i]) + mm[j]);  // NaN if < 0
    }
  }
  BlockStats stats;
  Scalar trace = 0;  // np.trace in the working dtype
  for (Eigen::Index i = 0; i < pool; ++i) {
    const Scalar own = dist(i, i);
    trace += own;
    int64_t closer = 0;
    if (std::isnan(own)) {
      closer = pool;  // numpy sorts NaN last
    } else {
      for (Eigen::Index j = 0; j < pool; ++j) closer += dist(i, j) < own;
    }
    for (int k = 0; k < kTopK; ++k) stats.hits[k] += closer <= k;
  }
  stats.trace = static_cast<double>(trace);
  return stats;
}

template <typename Scalar>
void CheckDiversityInput(const RowMatrix<Scalar>& acts,
                         int64_t times,
                         const char* field) {
  if (times < 1 || times > acts.rows()) {
    throw InputError("eval",
                     field,
                     "needs 1 <= times <= N, got times " +
                         std::to_string(times) + " for " + Shape(acts));
  }
}

// Mean over pairs of |a[first[p]] - b[second[p]]|, distances in Scalar.
template <typename Scalar>
double MeanPairDistance(const RowMatrix<Scalar>& acts,
                        const std::vector<int64_t>& first,
                        const std::vector<int64_t>& second,
                        int64_t offset_stride,
                        int64_t groups) {
  double sum = 0.0;
  for (int64_t g = 0; g < groups; ++g) {
    const int64_t base = g * offset_stride;
    for (size_t p = 0; p < first.size(); ++p) {
      const Scalar d =
          std::sqrt((acts.row(base + first[p]) - acts.row(base + second[p]))
                        .squaredNorm());
      sum += static_cast<double>(d);
    }
  }
  return sum / static_cast<double>(groups * first.size());
}

}  // namespace

template <typename Scalar>
MatchingResult RPrecisionAndMatching(const RowMatrix<Scalar>& text,
                                     const RowMatrix<Scalar>& motion,
                                     int pool,
                                     int threads) {
  if (text.rows() != motion.rows() || text.cols() != motion.cols() ||
      text.cols() < 1) {
    throw InputError("eval",
                     "RPrecisionAndMatching",
                     "text and motion must both be [N, D] of equal shape, "
                     "got text " +
                         Shape(text) + " and motion " + Shape(motion));
  }
  if (pool < 1 || text.rows() < pool) {
    throw InputError("eval",
                     "RPrecisionAndMatching",
                     "needs at least one block of " + std::to_string(pool) +
                         " rows, got " + std::to_string(text.rows()));
  }
  MatchingResult r;
  r.n_rows = text.rows();
  r.pool = pool;
  r.n_blocks = text.rows() / pool;
  r.n_evaluated = r.n_blocks * pool;
  std::vector<BlockStats> blocks(static_cast<size_t>(r.n_blocks));
  ParallelFor(r.n_blocks, threads, Schedule::kStatic, [&](int64_t b) {
    blocks[b] = ScoreBlock(text, motion, b * pool, pool);
  });
  double trace_sum = 0.0;
  for (const BlockStats& s : blocks) {
    for (int k = 0; k < kTopK; ++k) r.hits[k] += s.hits[k];
    trace_sum += s.trace;  // in block order: independent of the threads
  }
  for (int k = 0; k < kTopK; ++k) {
    r.r_precision[k] =
        static_cast<double>(r.hits[k]) / static_cast<double>(r.n_evaluated);
  }
  r.matching_score = trace_sum / static_cast<double>(r.n_evaluated);
  return r;
}

template <typename Scalar>
double Diversity(const RowMatrix<Scalar>& acts,
                 int64_t times,
                 LegacyRandomState* rng) {
  CheckDiversityInput(acts, times, "Diversity");
  const std::vector<int64_t> first = rng->Choice(acts.rows(), times);
  const std::vector<int64_t> second = rng->Choice(acts.rows(), times);
  return MeanPairDistance(acts, first, second, 0, 1);
}

template <typename Scalar>
double MultiModality(const RowMatrix<Scalar>& acts,
                     int64_t repeats,
                     int64_t times,
                     LegacyRandomState* rng) {
  if (repeats < 2 || acts.rows() < repeats || acts.rows() % repeats != 0) {
    throw InputError("eval",
                     "MultiModality",
                     "rows must be n_texts * repeats with repeats >= 2, got " +
                         Shape(acts) + " for repeats " +
                         std::to_string(repeats));
  }
  if (times < 1 || times >= repeats) {
    throw InputError("eval",
                     "MultiModality",
                     "needs 1 <= times < repeats, got times " +
                         std::to_string(times) + " for repeats " +
                         std::to_string(repeats));
  }
  const std::vector<int64_t> first = rng->Choice(repeats, times);
  const std::vector<int64_t> second = rng->Choice(repeats, times);
  return MeanPairDistance(acts, first, second, repeats, acts.rows() / repeats);
}

MeanInterval MeanAndInterval(const std::vector<double>& values) {
  if (values.empty()) {
    throw InputError("eval", "MeanAndInterval", "no replications");
  }
  const double n = static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += v;
  MeanInterval r;
  r.mean = sum / n;
  double sq = 0.0;
  for (double v : values) sq += (v - r.mean) * (v - r.mean);
  r.ci = kCiZ * std::sqrt(sq / n) / std::sqrt(n);  // np.std: ddof = 0
  return r;
}

std::vector<MeanInterval> MeanAndIntervalEach(
    const std::vector<std::vector<double>>& values) {
  if (values.empty()) {
    throw InputError("eval", "MeanAndIntervalEach", "no replications");
  }
  const size_t width = values[0].size();
  std::vector<MeanInterval> out;
  for (size_t k = 0; k < width; ++k) {
    std::vector<double> column;
    for (const std::vector<double>& row : values) {
      if (row.size() != width) {
        throw InputError(
            "eval",
            "MeanAndIntervalEach",
            "replications differ in length: " + std::to_string(row.size()) +
                " vs " + std::to_string(width));
      }
      column.push_back(row[k]);
    }
    out.push_back(MeanAndInterval(column));
  }
  return out;
}

template <typename Scalar>
PassResult EvaluatePass(const RowMatrix<Scalar>& text,
                        const RowMatrix<Scalar>& motion,
                        const RowMatrix<Scalar>* gt,
                        int pool,
                        int64_t diversity_times,
                        uint32_t seed,
                        int threads) {
  PassResult r;
  r.matching = RPrecisionAndMatching(text, motion, pool, threads);
  if (gt == nullptr) return r;
  r.has_gt = true;
  r.fid = Fid(*gt, motion, &r.fid_details, threads);
  LegacyRandomState rng(seed);
  r.diversity_times = diversity_times;
  r.diversity = Diversity(motion, diversity_times, &rng);
  r.diversity_gt = Diversity(*gt, diversity_times, &rng);
  return r;
}

#define COMAND_EVAL_INSTANTIATE(S)                                \
  template MatchingResult RPrecisionAndMatching<S>(               \
      const RowMatrix<S>&, const RowMatrix<S>&, int, int);        \
  template double Diversity<S>(                                   \
      const RowMatrix<S>&, int64_t, LegacyRandomState*);          \
  template double MultiModality<S>(                               \
      const RowMatrix<S>&, int64_t, int64_t, LegacyRandomState*); \
  template PassResult EvaluatePass<S>(const RowMatrix<S>&,        \
                                      const RowMatrix<S>&,        \
                                      const RowMatrix<S>*,        \
                                      int,                        \
                                      int64_t,                    \
                                      uint32_t,                   \
                                      int);
COMAND_EVAL_INSTANTIATE(float)
COMAND_EVAL_INSTANTIATE(double)
#undef COMAND_EVAL_INSTANTIATE

}  // namespace comand::eval
