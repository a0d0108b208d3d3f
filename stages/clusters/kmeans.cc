#include "stages/clusters/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"

namespace comand::clusters {
namespace {

// Fixed chunks of points: every reduction sums chunk partials in chunk order,
// so the bits do not depend on the thread count (style.md §11).
constexpr int64_t kChunk = 4096;
// Relative slack on Hamerly's bounds. Float distances carry a relative error
// of about 1e-6; bounds widened by 1e-4 only skip a point when its computed
// nearest centre is certainly the assigned one, so the assignment is the
// argmin of the same float distances that plain Lloyd would take.
constexpr double kSlack = 1e-4;

int64_t NumChunks(int64_t n) { return (n + kChunk - 1) / kChunk; }

// Calls body(chunk, begin, end) for every chunk of [0, n), in parallel.
// One thread runs inline, without an OpenMP region (restarts may already run
// in parallel, and regions must not nest).
template <typename Body>
void ForChunks(int64_t n, int threads, const Body& body) {
  if (threads == 1) {
    for (int64_t c = 0; c < NumChunks(n); ++c) {
      body(c, c * kChunk, std::min(n, (c + 1) * kChunk));
    }
    return;
  }
  ParallelFor(NumChunks(n), threads, Schedule::kStatic, [&](int64_t c) {
    body(c, c * kChunk, std::min(n, (c + 1) * kChunk));
  });
}

// Uniform double in [0, 1) from the top 53 bits (portable, unlike
// std::uniform_real_distribution).
double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// Mean over columns of the population variance of each column (float64).
double MeanVariance(const RowMatrixXf& x) {
  const Eigen::MatrixXd xd = x.cast<double>();
  double total = 0.0;
  for (Eigen::Index j = 0; j < xd.cols(); ++j) {
    const double mean = xd.col(j).mean();
    total += (xd.col(j).array() - mean).square().mean();
  }
  return total / static_cast<double>(xd.cols());
}

// numpy.searchsorted(cumsum(w), r, side="left") with the cumulative sum taken
// chunk by chunk from the chunk totals; clipped to n - 1 like scikit-learn.
int64_t SearchCumulative(const std::vector<float>& w,
                         const std::vector<double>& chunk_sums,
                         double r) {
  const int64_t n = static_cast<int64_t>(w.size());
  double acc = 0.0;
  for (size_t c = 0; c < chunk_sums.size(); ++c) {
    if (acc + chunk_sums[c] < r) {
      acc += chunk_sums[c];
      continue;
    }
    const int64_t end = std::min<int64_t>(n, (c + 1) * kChunk);
    for (int64_t i = c * kChunk; i < end; ++i) {
      acc += w[i];
      if (acc >= r) return i;
    }
  }
  return n - 1;
}

// Half the distance from each centre to its nearest other centre (float64).
std::vector<double> HalfNearestCentreDistance(const RowMatrixXf& c) {
  const int k = static_cast<int>(c.rows());
  std::vector<double> s(k, std::numeric_limits<double>::infinity());
  for (int a = 0; a < k; ++a) {
    for (int b = a + 1; b < k; ++b) {
      const double d =
          0.5 * (c.row(a).cast<double>() - c.row(b).cast<double>()).norm();
      s[a] = std::min(s[a], d);
      s[b] = std::min(s[b], d);
    }
  }
  return s;
}

// Per-point state of Hamerly's algorithm.
struct HamerlyState {
  std::vector<int32_t> labels;
  std::vector<double> upper;  // >= distance to the assigned centre
  std::vector<double> lower;  // <= distance to every other centre
};

// Nearest and second-nearest centre of x_i by plain float distances.
void FullAssign(const float* xi,
                const RowMatrixXf& c,
                int64_t i,
                HamerlyState* st) {
  const int d = static_cast<int>(c.cols());
  float best = std::numeric_limits<float>::infinity();
  float second = best;
  int32_t best_j = 0;
  for (int j = 0; j < c.rows(); ++j) {
    const float dj = SquaredDistance(xi, c.row(j).data(), d);
    if (dj < best) {
      second = best;
      best = dj;
      best_j = j;
    } else if (dj < second) {
      second = dj;
    }
  }
  st->labels[i] = best_j;
  st->upper[i] = std::sqrt(static_cast<double>(best)) * (1.0 + kSlack);
  st->lower[i] = std::sqrt(static_cast<double>(second)) * (1.0 - kSlack);
}

// Assignment step. `shift` holds how far each centre moved since the bounds
// were set (empty on the first call, which assigns every point in full).
void AssignStep(const RowMatrixXf& x,
                const RowMatrixXf& c,
                const std::vector<double>& shift,
                int threads,
                HamerlyState* st) {
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  const bool first = shift.empty();
  std::vector<double> s;
  int max1 = 0, max2 = -1;  // the two largest shifts, for the lower bounds
  if (!first) {
    s = HalfNearestCentreDistance(c);
    for (int j = 1; j < static_cast<int>(shift.size()); ++j) {
      if (shift[j] > shift[max1]) {
        max2 = max1;
        max1 = j;
      } else if (max2 < 0 || shift[j] > shift[max2]) {
        max2 = j;
      }
    }
  }
  ForChunks(n, threads, [&](int64_t, int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const float* xi = x.row(i).data();
      if (first) {
        FullAssign(xi, c, i, st);
        continue;
      }
      const int32_t a = st->labels[i];
      st->upper[i] += shift[a];
      const int other = (a == max1) ? max2 : max1;
      st->lower[i] -= other >= 0 ? shift[other] : 0.0;
      const double m = std::max(s[a] * (1.0 - kSlack), st->lower[i]);
      if (st->upper[i] < m) continue;
      const double u = std::sqrt(
          static_cast<double>(SquaredDistance(xi, c.row(a).data(), d)));
      st->upper[i] = u * (1.0 + kSlack);
      if (st->upper[i] < m) continue;
      FullAssign(xi, c, i, st);
    }
  });
}

// Sum over points of the squared float distance to the assigned centre.
double Inertia(const RowMatrixXf& x,
               const RowMatrixXf& c,
               const std::vector<int32_t>& labels,
               int threads) {
  std::vector<double> partial(NumChunks(x.rows()), 0.0);
  const int d = static_cast<int>(x.cols());
  ForChunks(x.rows(), threads, [&](int64_t ch, int64_t begin, int64_t end) {
    double acc = 0.0;
    for (int64_t i = begin; i < end; ++i) {
      acc += SquaredDistance(x.row(i).data(), c.row(labels[i]).data(), d);
    }
    partial[ch] = acc;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// Moves each empty cluster onto the point farthest from its centre (largest
// distance first, lower index on ties), taking that point out of its old
// cluster's sum, as scikit-learn's _relocate_empty_clusters_dense does.
void RelocateEmpty(const RowMatrixXf& x,
                   const RowMatrixXf& c,
                   const std::vector<int32_t>& labels,
                   int threads,
                   Eigen::MatrixXd* sums,
                   std::vector<int64_t>* counts) {
  std::vector<int> empty;
  for (int j = 0; j < static_cast<int>(counts->size()); ++j) {
    if ((*counts)[j] == 0) empty.push_back(j);
  }
  if (empty.empty()) return;
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  std::vector<float> dist(n);
  ForChunks(n, threads, [&](int64_t, int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      dist[i] = SquaredDistance(x.row(i).data(), c.row(labels[i]).data(), d);
    }
  });
  std::vector<int64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  const size_t m = std::min(empty.size(), static_cast<size_t>(n));
  std::partial_sort(
      order.begin(), order.begin() + m, order.end(), [&](int64_t a, int64_t b) {
        return dist[a] > dist[b] || (dist[a] == dist[b] && a < b);
      });
  for (size_t e = 0; e < m; ++e) {
    const int64_t p = order[e];
    const Eigen::RowVectorXd xp = x.row(p).cast<double>();
    sums->row(labels[p]) -= xp;
    (*counts)[labels[p]] -= 1;
    sums->row(empty[e]) = xp;
    (*counts)[empty[e]] = 1;
  }
}

}  // namespace

void KMeansOptions::Check(const ConfigNode& node) const {
  CheckGt(node, "k", k, 1);
  CheckGt(node, "n_init", n_init, 0);
  CheckGt(node, "max_iter", max_iter, 0);
  CheckGe(node, "tol", tol, 0.0);
}

KMeansOptions ReadKMeansOptions(const ConfigNode& node) {
  KMeansOptions options;
  node.Read("k", &options.k);
  node.Read("n_init", &options.n_init);
  node.Read("max_iter", &options.max_iter);
  node.Read("tol", &options.tol);
  options.Check(node);
  return options;
}

RowMatrixXf KMeansPlusPlus(const RowMatrixXf& x,
                           int k,
                           uint64_t rng_seed,
                           int threads) {
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  CHECK_GE(n, k);
  CHECK_GT(k, 0);
  std::mt19937_64 rng(rng_seed);
  RowMatrixXf centres(k, d);
  const int64_t first =
      std::min<int64_t>(n - 1, static_cast<int64_t>(Uniform01(&rng) * n));
  centres.row(0) = x.row(first);
  std::vector<float> closest(n);
  std::vector<double> chunk_pot(NumChunks(n), 0.0);
  ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
    double acc = 0.0;
    for (int64_t i = begin; i < end; ++i) {
      closest[i] = SquaredDistance(x.row(i).data(), centres.row(0).data(), d);
      acc += closest[i];
    }
    chunk_pot[ch] = acc;
  });
  double pot = std::accumulate(chunk_pot.begin(), chunk_pot.end(), 0.0);
  const int trials = 2 + static_cast<int>(std::floor(std::log(k)));
  std::vector<int64_t> cand(trials);
  // cand_dist[i * trials + t]: min(closest_i, d(x_i, candidate t)).
  std::vector<float> cand_dist(static_cast<size_t>(n) * trials);
  std::vector<double> cand_chunk(chunk_pot.size() * trials);
  for (int c = 1; c < k; ++c) {
    for (int t = 0; t < trials; ++t) {
      cand[t] = SearchCumulative(closest, chunk_pot, Uniform01(&rng) * pot);
    }
    ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
      std::vector<double> acc(trials, 0.0);
      for (int64_t i = begin; i < end; ++i) {
        for (int t = 0; t < trials; ++t) {
          const float dd =
              SquaredDistance(x.row(i).data(), x.row(cand[t]).data(), d);
          const float v = std::min(closest[i], dd);
          cand_dist[i * trials + t] = v;
          acc[t] += v;
        }
      }
      for (int t = 0; t < trials; ++t) cand_chunk[ch * trials + t] = acc[t];
    });
    int best = 0;
    double best_pot = std::numeric_limits<double>::infinity();
    for (int t = 0; t < trials; ++t) {
      double p = 0.0;
      for (size_t ch = 0; ch < chunk_pot.size(); ++ch) {
        p += cand_chunk[ch * trials + t];
      }
      if (p < best_pot) {
        best_pot = p;
        best = t;
      }
    }
    centres.row(c) = x.row(cand[best]);
    pot = best_pot;
    for (size_t ch = 0; ch < chunk_pot.size(); ++ch) {
      chunk_pot[ch] = cand_chunk[ch * trials + best];
    }
    for (int64_t i = 0; i < n; ++i) closest[i] = cand_dist[i * trials + best];
  }
  return centres;
}

KMeansResult LloydFromCentroids(const RowMatrixXf& x,
                                const RowMatrixXf& initial_centroids,
                                const KMeansOptions& options) {
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  const int k = static_cast<int>(initial_centroids.rows());
  CHECK_EQ(initial_centroids.cols(), d);
  CHECK_GT(k, 0);
  const int threads = EffectiveThreads(options.threads);
  const double tol = options.tol * MeanVariance(x);
  RowMatrixXf c = initial_centroids;
  HamerlyState st{std::vector<int32_t>(n, -1),
                  std::vector<double>(n),
                  std::vector<double>(n)};
  std::vector<int32_t> labels_old(n, -1);
  std::vector<double> shift;  // empty: assign every point in full
  std::vector<Eigen::MatrixXd> partial(NumChunks(n));
  std::vector<std::vector<int64_t>> partial_counts(NumChunks(n));
  bool strict = false;
  int it = 0;
  while (it < options.max_iter) {
    AssignStep(x, c, shift, threads, &st);
    ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
      partial[ch].setZero(k, d);
      partial_counts[ch].assign(k, 0);
      for (int64_t i = begin; i < end; ++i) {
        partial[ch].row(st.labels[i]) += x.row(i).cast<double>();
        ++partial_counts[ch][st.labels[i]];
      }
    });
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, d);
    std::vector<int64_t> counts(k, 0);
    for (size_t ch = 0; ch < partial.size(); ++ch) {
      sums += partial[ch];
      for (int j = 0; j < k; ++j) counts[j] += partial_counts[ch][j];
    }
    RelocateEmpty(x, c, st.labels, threads, &sums, &counts);
    shift.assign(k, 0.0);
    double shift_total = 0.0;
    for (int j = 0; j < k; ++j) {
      if (counts[j] == 0) continue;  // keep the old centre
      const Eigen::RowVectorXf cj =
          (sums.row(j) / static_cast<double>(counts[j])).cast<float>();
      shift[j] = (cj.cast<double>() - c.row(j).cast<double>()).norm();
      shift_total += shift[j] * shift[j];
      c.row(j) = cj;
    }
    ++it;
    if (st.labels == labels_old) {
      strict = true;
      break;
    }
    if (shift_total <= tol) break;
    labels_old = st.labels;
  }
  // As scikit-learn: unless the labels converged, reassign them to the final
  // centres so that labels, centres and inertia agree.
  if (!strict) AssignStep(x, c, shift, threads, &st);
  KMeansResult result;
  result.inertia = Inertia(x, c, st.labels, threads);
  result.centroids = std::move(c);
  result.assignment = std::move(st.labels);
  result.iterations = it;
  result.best_init = 0;
  return result;
}

KMeansResult KMeans(const RowMatrixXf& x, const KMeansOptions& options) {
  CHECK_GT(options.k, 1);
  CHECK_GT(options.n_init, 0);
  if (x.cols() == 0) throw InputError("kmeans", "x", "expected d > 0 columns");
  if (x.rows() < options.k) {
    throw InputError("kmeans",
                     "x",
                     "expected at least k = " + std::to_string(options.k) +
                         " rows, got " + std::to_string(x.rows()));
  }
  // Restart r depends on r alone (its own generator, fixed-chunk sums), so
  // the restarts may run one per thread, which avoids a barrier per k-means++
  // centre and per Lloyd step; with fewer restarts than threads, the threads
  // share the points instead. Both give the same bits.
  const int threads = EffectiveThreads(options.threads);
  const bool outer = options.n_init >= threads && threads > 1;
  KMeansOptions inner = options;
  inner.threads = outer ? 1 : threads;
  std::vector<KMeansResult> runs(options.n_init);
  auto run_one = [&](int64_t r) {
    const RowMatrixXf init =
        KMeansPlusPlus(x, options.k, options.seed + r, inner.threads);
    runs[r] = LloydFromCentroids(x, init, inner);
    runs[r].best_init = static_cast<int>(r);
  };
  if (outer) {
    ParallelFor(options.n_init, threads, Schedule::kDynamic, run_one);
  } else {
    for (int r = 0; r < options.n_init; ++r) run_one(r);
  }
  int best = 0;
  for (int r = 1; r < options.n_init; ++r) {
    if (runs[r].inertia < runs[best].inertia) best = r;
  }
  return std::move(runs[best]);
}

ZScoreStats ZScore(RowMatrixXf* x) {
  const Eigen::Index d = x->cols();
  ZScoreStats stats{Eigen::VectorXd::Zero(d), Eigen::VectorXd::Ones(d)};
  if (x->rows() == 0) return stats;
  for (Eigen::Index j = 0; j < d; ++j) {
    const Eigen::VectorXd col = x->col(j).cast<double>();
    stats.mean[j] = col.mean();
    const double var = (col.array() - stats.mean[j]).square().mean();
    stats.std[j] = std::max(std::sqrt(var), 1e-12);
    x->col(j) = ((col.array() - stats.mean[j]) / stats.std[j]).cast<float>();
  }
  return stats;
}

}  // namespace comand::clusters
