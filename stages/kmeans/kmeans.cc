#include "stages/kmeans/kmeans.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"
#include "stages/kmeans/kmeans_distances.h"

namespace comand::clusters {
namespace {

// Fixed chunks of points: every reduction sums chunk partials in chunk order,
// so the bits do not depend on the thread count (style.md §11). A chunk holds
// whole blocks of kLanes points.
constexpr int64_t kChunk = 4096;
static_assert(kChunk % kLanes == 0, "a chunk holds whole blocks");
// Relative slack on Hamerly's bounds. Float distances carry a relative error
// of about 1e-6; bounds widened by 1e-4 only skip a point when its computed
// nearest centre is certainly the assigned one, so the assignment is the
// argmin of the same float distances that plain Lloyd would take.
constexpr double kSlack = 1e-4;

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

// Blocks [begin / kLanes, ceil(end / kLanes)) of the points [begin, end).
int64_t FirstBlock(int64_t begin) { return begin / kLanes; }
int64_t EndBlock(int64_t end) { return (end + kLanes - 1) / kLanes; }

// Sum of the kLanes lane partials of a chunk, in lane order.
double LaneTotal(const double* lanes) {
  double total = 0.0;
  for (int p = 0; p < kLanes; ++p) total += lanes[p];
  return total;
}

// Uniform double in [0, 1) from the top 53 bits (portable, unlike
// std::uniform_real_distribution).
double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// Mean over columns of the population variance of each column (float64,
// two passes in row order; no copy of x).
double MeanVariance(const RowMatrixXf& x) {
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  std::vector<double> mean(d, 0.0), var(d, 0.0);
  for (int64_t i = 0; i < n; ++i) {
    const float* row = x.row(i).data();
    for (int j = 0; j < d; ++j) mean[j] += row[j];
  }
  for (int j = 0; j < d; ++j) mean[j] /= static_cast<double>(n);
  for (int64_t i = 0; i < n; ++i) {
    const float* row = x.row(i).data();
    for (int j = 0; j < d; ++j) {
      const double t = row[j] - mean[j];
      var[j] += t * t;
    }
  }
  double total = 0.0;
  for (int j = 0; j < d; ++j) total += var[j] / static_cast<double>(n);
  return total / d;
}

// Squared distance with 8 float partial sums (vectorises without a
// horizontal dependency chain). Used only where a few ulps do not matter:
// Hamerly's upper bounds (widened by kSlack) and the inertia.
float FastSquaredDistance(const float* a, const float* b, int d) {
  float acc[8] = {0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f};
  int i = 0;
  for (; i + 8 <= d; i += 8) {
    for (int l = 0; l < 8; ++l) {
      const float t = a[i + l] - b[i + l];
      acc[l] += t * t;
    }
  }
  float tail = 0.f;
  for (; i < d; ++i) {
    const float t = a[i] - b[i];
    tail += t * t;
  }
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) +
         ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail;
}

// numpy.searchsorted(cumsum(w), r, side="left") over the first n weights,
// with the cumulative sum taken chunk by chunk from the chunk totals; clipped
// to n - 1 like scikit-learn. The chunk totals are summed lane-wise, so a
// scan may end a rounding short of its chunk's total: it then takes the
// chunk's last point of positive weight.
int64_t SearchCumulative(const std::vector<float>& w,
                         int64_t n,
                         const std::vector<double>& chunk_sums,
                         double r) {
  double acc = 0.0;
  for (size_t c = 0; c < chunk_sums.size(); ++c) {
    if (acc + chunk_sums[c] < r) {
      acc += chunk_sums[c];
      continue;
    }
    const int64_t end = std::min<int64_t>(n, (c + 1) * kChunk);
    int64_t last_positive = -1;
    for (int64_t i = c * kChunk; i < end; ++i) {
      acc += w[i];
      if (acc >= r) return i;
      if (w[i] > 0.f) last_positive = i;
    }
    if (last_positive >= 0) return last_positive;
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

// What every restart shares: the points and their blocked copy.
struct Dataset {
  Dataset(const RowMatrixXf& points, int threads)
      : x(points), blocks(points, threads) {}
  const RowMatrixXf& x;
  PointBlocks blocks;
};

// One k-means++ trial pass over all blocks: for candidate t (row t of
// cand), cand_min[(b * trials + t) * kLanes + p] gets the new closest of
// lane p of block b and cand_chunk[ch * trials + t] chunk ch's potential,
// summed lane-wise over the chunk's blocks and then over the lanes.
void CandidatePass(const Dataset& data,
                   const RowMatrixXf& cand,
                   const std::vector<float>& closest,
                   int threads,
                   std::vector<float>* cand_min,
                   std::vector<double>* cand_chunk) {
  const int64_t n = data.x.rows();
  const int d = static_cast<int>(cand.cols());
  const int trials = static_cast<int>(cand.rows());
  ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
    std::vector<double> lanes(static_cast<size_t>(trials) * kLanes, 0.0);
    for (int64_t b = FirstBlock(begin); b < EndBlock(end); ++b) {
      BlockCandidatePotentials(data.blocks.block(b),
                               d,
                               cand.data(),
                               trials,
                               closest.data() + b * kLanes,
                               cand_min->data() + b * trials * kLanes,
                               lanes.data());
    }
    for (int t = 0; t < trials; ++t) {
      (*cand_chunk)[ch * trials + t] = LaneTotal(lanes.data() + t * kLanes);
    }
  });
}

// Greedy k-means++ on prepared data (see KMeansPlusPlus).
RowMatrixXf Seed(const Dataset& data, int k, uint64_t rng_seed, int threads) {
  const RowMatrixXf& x = data.x;
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  std::mt19937_64 rng(rng_seed);
  RowMatrixXf centres(k, d);
  const int64_t first =
      std::min<int64_t>(n - 1, static_cast<int64_t>(Uniform01(&rng) * n));
  centres.row(0) = x.row(first);
  // closest[i]: squared distance of point i to its nearest centre so far.
  // The padding lanes of the last block stay 0, so they add nothing.
  std::vector<float> closest(data.blocks.num_blocks() * kLanes, 0.f);
  std::fill(closest.begin(),
            closest.begin() + n,
            std::numeric_limits<float>::infinity());
  std::vector<double> chunk_pot(NumChunks(n), 0.0);
  // closest = min(closest, d(., centre 0)); chunk_pot gets the chunk sums.
  ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
    double lanes[kLanes] = {};
    for (int64_t b = FirstBlock(begin); b < EndBlock(end); ++b) {
      float* cl = closest.data() + b * kLanes;
      BlockMinDistance(data.blocks.block(b), d, centres.row(0).data(), cl);
      for (int p = 0; p < kLanes; ++p) lanes[p] += cl[p];
    }
    chunk_pot[ch] = LaneTotal(lanes);
  });
  double pot = std::accumulate(chunk_pot.begin(), chunk_pot.end(), 0.0);
  const int trials = 2 + static_cast<int>(std::floor(std::log(k)));
  RowMatrixXf cand(trials, d);
  std::vector<double> cand_chunk(chunk_pot.size() * trials);
  std::vector<float> cand_min(closest.size() * trials);
  for (int c = 1; c < k; ++c) {
    for (int t = 0; t < trials; ++t) {
      cand.row(t) =
          x.row(SearchCumulative(closest, n, chunk_pot, Uniform01(&rng) * pot));
    }
    CandidatePass(data, cand, closest, threads, &cand_min, &cand_chunk);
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
    centres.row(c) = cand.row(best);
    pot = best_pot;
    for (size_t ch = 0; ch < chunk_pot.size(); ++ch) {
      chunk_pot[ch] = cand_chunk[ch * trials + best];
    }
    for (size_t b = 0; b < closest.size() / kLanes; ++b) {
      std::copy_n(cand_min.data() + (b * trials + best) * kLanes,
                  kLanes,
                  closest.data() + b * kLanes);
    }
  }
  return centres;
}

// Per-point state of Hamerly's algorithm.
struct HamerlyState {
  std::vector<int32_t> labels;
  std::vector<double> upper;  // >= distance to the assigned centre
  std::vector<double> lower;  // <= distance to every other centre
};

// Sets point i's label and bounds from lane q of a block's nearest two.
void SetNearest(const BlockNearest& nearest,
                int q,
                int64_t i,
                HamerlyState* st) {
  st->labels[i] = nearest.label[q];
  st->upper[i] =
      std::sqrt(static_cast<double>(nearest.best[q])) * (1.0 + kSlack);
  st->lower[i] =
      std::sqrt(static_cast<double>(nearest.second[q])) * (1.0 - kSlack);
}

// First assignment of the points [begin, end) (whole blocks but the last):
// every point in full, straight from the blocked copy.
void AssignAllChunk(const Dataset& data,
                    const RowMatrixXf& c,
                    int64_t begin,
                    int64_t end,
                    HamerlyState* st) {
  const int64_t n = data.x.rows();
  const int d = static_cast<int>(c.cols());
  const int k = static_cast<int>(c.rows());
  BlockNearest nearest;
  for (int64_t b = FirstBlock(begin); b < EndBlock(end); ++b) {
    BlockNearestTwo(data.blocks.block(b), d, c.data(), k, &nearest);
    const int lanes =
        static_cast<int>(std::min<int64_t>(kLanes, n - b * kLanes));
    for (int q = 0; q < lanes; ++q) SetNearest(nearest, q, b * kLanes + q, st);
  }
}

// What a Hamerly step needs per assigned centre a, built once per step.
struct HamerlyTables {
  std::vector<double> shift;  // how far centre a moved since the bounds
  std::vector<double> drop;   // the largest shift of the other centres
  std::vector<double> half;   // half the distance to a's nearest other
                              // centre, less the slack
};

HamerlyTables MakeTables(const RowMatrixXf& c,
                         const std::vector<double>& shift) {
  const int k = static_cast<int>(c.rows());
  int max1 = 0, max2 = -1;  // the two largest shifts, for the lower bounds
  for (int j = 1; j < k; ++j) {
    if (shift[j] > shift[max1]) {
      max2 = max1;
      max1 = j;
    } else if (max2 < 0 || shift[j] > shift[max2]) {
      max2 = j;
    }
  }
  HamerlyTables t{shift, std::vector<double>(k), HalfNearestCentreDistance(c)};
  for (int a = 0; a < k; ++a) {
    const int other = (a == max1) ? max2 : max1;
    t.drop[a] = other >= 0 ? shift[other] : 0.0;
    t.half[a] *= 1.0 - kSlack;
  }
  return t;
}

// A later assignment step on the points [begin, end). A first, branch-free
// pass moves the bounds and lists the points they cannot settle; those get
// a tighter upper bound, and the ones still unsettled are gathered kLanes
// at a time and assigned in full by the blocked kernel.
void AssignChunk(const Dataset& data,
                 const RowMatrixXf& c,
                 const HamerlyTables& t,
                 int64_t begin,
                 int64_t end,
                 HamerlyState* st) {
  const RowMatrixXf& x = data.x;
  const int d = static_cast<int>(x.cols());
  const int k = static_cast<int>(c.rows());
  std::vector<int64_t> open(end - begin);
  int64_t num_open = 0;
  for (int64_t i = begin; i < end; ++i) {
    const int32_t a = st->labels[i];
    const double upper = st->upper[i] + t.shift[a];
    const double lower = st->lower[i] - t.drop[a];
    st->upper[i] = upper;
    st->lower[i] = lower;
    open[num_open] = i;
    num_open += upper >= std::max(t.half[a], lower);
  }
  int64_t pending[kLanes];
  int m = 0;
  std::vector<float> gathered;
  BlockNearest nearest;
  for (int64_t o = 0; o < num_open; ++o) {
    const int64_t i = open[o];
    const int32_t a = st->labels[i];
    const double u = std::sqrt(static_cast<double>(
        FastSquaredDistance(x.row(i).data(), c.row(a).data(), d)));
    st->upper[i] = u * (1.0 + kSlack);
    pending[m] = i;
    m += st->upper[i] >= std::max(t.half[a], st->lower[i]);
    if (m == kLanes || (o + 1 == num_open && m > 0)) {
      GatherBlock(x, pending, m, &gathered);
      BlockNearestTwo(gathered.data(), d, c.data(), k, &nearest);
      for (int q = 0; q < m; ++q) SetNearest(nearest, q, pending[q], st);
      m = 0;
    }
  }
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
      acc += FastSquaredDistance(x.row(i).data(), c.row(labels[i]).data(), d);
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
                   RowMatrixXd* sums,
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

// Centroid sums (float64, row-major [k][d]) and counts of the labels of the
// points [begin, end), into one chunk's buffers.
void SumChunk(const RowMatrixXf& x,
              const std::vector<int32_t>& labels,
              int k,
              int64_t begin,
              int64_t end,
              double* sums,
              int64_t* counts) {
  const int d = static_cast<int>(x.cols());
  std::fill(sums, sums + k * d, 0.0);
  std::fill(counts, counts + k, 0);
  for (int64_t i = begin; i < end; ++i) {
    const float* row = x.row(i).data();
    double* s = sums + static_cast<int64_t>(labels[i]) * d;
    for (int j = 0; j < d; ++j) s[j] += row[j];
    ++counts[labels[i]];
  }
}

// The centroid sums and counts of all chunks, added serially in chunk order
// (the same bits for any thread count).
void MergeChunkSums(const std::vector<double>& partial,
                    const std::vector<int64_t>& partial_counts,
                    int64_t chunks,
                    int k,
                    int d,
                    RowMatrixXd* sums,
                    std::vector<int64_t>* counts) {
  sums->setZero(k, d);
  counts->assign(k, 0);
  for (int64_t ch = 0; ch < chunks; ++ch) {
    *sums += Eigen::Map<const RowMatrixXd>(partial.data() + ch * k * d, k, d);
    for (int j = 0; j < k; ++j) (*counts)[j] += partial_counts[ch * k + j];
  }
}

// Moves each non-empty centre to its members' mean; `shift` [k] gets each
// centre's move (L2). Returns the sum of the squared moves.
double MoveCentroids(const RowMatrixXd& sums,
                     const std::vector<int64_t>& counts,
                     RowMatrixXf* c,
                     std::vector<double>* shift) {
  const int k = static_cast<int>(counts.size());
  shift->assign(k, 0.0);
  double shift_total = 0.0;
  for (int j = 0; j < k; ++j) {
    if (counts[j] == 0) continue;  // keep the old centre
    const Eigen::RowVectorXf cj =
        (sums.row(j) / static_cast<double>(counts[j])).cast<float>();
    (*shift)[j] = (cj.cast<double>() - c->row(j).cast<double>()).norm();
    shift_total += (*shift)[j] * (*shift)[j];
    c->row(j) = cj;
  }
  return shift_total;
}

// One Hamerly-Lloyd run on prepared data; tol is absolute (squared shift).
KMeansResult Lloyd(const Dataset& data,
                   const RowMatrixXf& initial_centroids,
                   int max_iter,
                   double tol,
                   int threads) {
  const RowMatrixXf& x = data.x;
  const int64_t n = x.rows();
  const int d = static_cast<int>(x.cols());
  const int k = static_cast<int>(initial_centroids.rows());
  const Clock::time_point t0 = Clock::now();
  double first_seconds = 0.0;
  RowMatrixXf c = initial_centroids;
  HamerlyState st{std::vector<int32_t>(n, -1),
                  std::vector<double>(n),
                  std::vector<double>(n)};
  std::vector<int32_t> labels_old(n, -1);
  std::vector<double> shift;
  const int64_t chunks = NumChunks(n);
  std::vector<double> partial(static_cast<size_t>(chunks) * k * d);
  std::vector<int64_t> partial_counts(static_cast<size_t>(chunks) * k);
  RowMatrixXd sums;
  std::vector<int64_t> counts;
  bool strict = false;
  int it = 0;
  while (it < max_iter) {
    // Assignment and sums chunk by chunk, while the chunk's rows are cached.
    const HamerlyTables tables =
        it == 0 ? HamerlyTables{} : MakeTables(c, shift);
    ForChunks(n, threads, [&](int64_t ch, int64_t begin, int64_t end) {
      if (it == 0) {
        AssignAllChunk(data, c, begin, end, &st);
      } else {
        AssignChunk(data, c, tables, begin, end, &st);
      }
      SumChunk(x,
               st.labels,
               k,
               begin,
               end,
               partial.data() + ch * k * d,
               partial_counts.data() + ch * k);
    });
    if (it == 0) first_seconds = SecondsSince(t0);
    MergeChunkSums(partial, partial_counts, chunks, k, d, &sums, &counts);
    RelocateEmpty(x, c, st.labels, threads, &sums, &counts);
    const double shift_total = MoveCentroids(sums, counts, &c, &shift);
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
  if (!strict) {
    const HamerlyTables tables = MakeTables(c, shift);
    ForChunks(n, threads, [&](int64_t, int64_t begin, int64_t end) {
      AssignChunk(data, c, tables, begin, end, &st);
    });
  }
  KMeansResult result;
  result.inertia = Inertia(x, c, st.labels, threads);
  result.centroids = std::move(c);
  result.assignment = std::move(st.labels);
  result.iterations = it;
  result.best_init = 0;
  result.first_assign_seconds = first_seconds;
  result.lloyd_seconds = SecondsSince(t0) - first_seconds;
  return result;
}

}  // namespace

const OptionList<KMeansOptions>& KMeansOptionFields() {
  using O = KMeansOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, k, "clusters (the paper's K)").Gt(1))
          .Add(COMAND_OPTION(
                   O, n_init, "k-means++ restarts; the lowest inertia wins")
                   .Gt(0))
          .Add(COMAND_OPTION(O, max_iter, "Lloyd iterations per restart").Gt(0))
          .Add(COMAND_OPTION(O,
                             tol,
                             "convergence tolerance, relative to "
                             "mean(var(x, axis=0)) as scikit-learn")
                   .Ge(0))
          .Add(COMAND_NOT_KEY(O, seed, "restart r draws from seed + r (run)"))
          .Add(COMAND_NOT_KEY(O, threads, "OpenMP threads (run)"));
  return list;
}

void KMeansOptions::Check(const ConfigNode& node) const {
  KMeansOptionFields().CheckRanges(*this, node);
}

KMeansOptions ReadKMeansOptions(const ConfigNode& node) {
  return KMeansOptionFields().Read(node, /*reject_unknown=*/false);
}

RowMatrixXf KMeansPlusPlus(const RowMatrixXf& x,
                           int k,
                           uint64_t rng_seed,
                           int threads) {
  CHECK_GE(x.rows(), k);
  CHECK_GT(k, 0);
  threads = EffectiveThreads(threads);
  return Seed(Dataset(x, threads), k, rng_seed, threads);
}

KMeansResult LloydFromCentroids(const RowMatrixXf& x,
                                const RowMatrixXf& initial_centroids,
                                const KMeansOptions& options) {
  CHECK_EQ(initial_centroids.cols(), x.cols());
  CHECK_GT(initial_centroids.rows(), 0);
  const int threads = EffectiveThreads(options.threads);
  return Lloyd(Dataset(x, threads),
               initial_centroids,
               options.max_iter,
               options.tol * MeanVariance(x),
               threads);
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
  // share the points instead. Both give the same bits. The blocked copy of
  // the points and the tolerance are computed once for all restarts.
  const int threads = EffectiveThreads(options.threads);
  const bool outer = options.n_init >= threads && threads > 1;
  const int inner = outer ? 1 : threads;
  const Dataset data(x, threads);
  const double tol = options.tol * MeanVariance(x);
  std::vector<KMeansResult> runs(options.n_init);
  auto run_one = [&](int64_t r) {
    const Clock::time_point t0 = Clock::now();
    const RowMatrixXf init = Seed(data, options.k, options.seed + r, inner);
    const double seeding_seconds = SecondsSince(t0);
    runs[r] = Lloyd(data, init, options.max_iter, tol, inner);
    runs[r].best_init = static_cast<int>(r);
    runs[r].seeding_seconds = seeding_seconds;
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
  KMeansResult result = std::move(runs[best]);
  result.seeding_seconds = result.first_assign_seconds = 0.0;
  result.lloyd_seconds = 0.0;
  for (const KMeansResult& r : runs) {
    result.seeding_seconds += r.seeding_seconds;
    result.first_assign_seconds += r.first_assign_seconds;
    result.lloyd_seconds += r.lloyd_seconds;
  }
  return result;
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
