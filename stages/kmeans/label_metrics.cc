#include "stages/kmeans/label_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "pipeline/core/error.h"

namespace comand::clusters {
namespace {

// Contingency table of the labelled items: rows are truth classes, columns
// predicted clusters, both in increasing label order.
struct Contingency {
  std::vector<std::vector<int64_t>> n;  // [classes][clusters]
  std::vector<int64_t> rows, cols;      // marginals
  int64_t total = 0;
};

Contingency Tabulate(const std::vector<int32_t>& predicted,
                     const std::vector<int32_t>& truth) {
  if (predicted.size() != truth.size()) {
    throw InputError("label_metrics",
                     "predicted",
                     "expected " + std::to_string(truth.size()) +
                         " labels (as truth), got " +
                         std::to_string(predicted.size()));
  }
  std::map<int32_t, int> classes, clusters;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] < 0) continue;
    classes.emplace(truth[i], 0);
    clusters.emplace(predicted[i], 0);
  }
  int index = 0;
  for (auto& kv : classes) kv.second = index++;
  index = 0;
  for (auto& kv : clusters) kv.second = index++;
  Contingency t;
  t.n.assign(classes.size(), std::vector<int64_t>(clusters.size(), 0));
  t.rows.assign(classes.size(), 0);
  t.cols.assign(clusters.size(), 0);
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] < 0) continue;
    const int a = classes[truth[i]], b = clusters[predicted[i]];
    ++t.n[a][b];
    ++t.rows[a];
    ++t.cols[b];
    ++t.total;
  }
  return t;
}

// Entropy (nats) of a labeling from its cluster sizes.
double Entropy(const std::vector<int64_t>& sizes, int64_t total) {
  double h = 0.0;
  for (const int64_t s : sizes) {
    if (s == 0) continue;
    const double p = static_cast<double>(s) / static_cast<double>(total);
    h -= p * std::log(p);
  }
  return h;
}

}  // namespace

double NormalizedMutualInfo(const std::vector<int32_t>& predicted,
                            const std::vector<int32_t>& truth) {
  const Contingency t = Tabulate(predicted, truth);
  // sklearn: both labelings a single cluster (or empty) is a perfect match.
  if (t.rows.size() == t.cols.size() && t.rows.size() <= 1) return 1.0;
  const double n = static_cast<double>(t.total);
  double mi = 0.0;
  for (size_t a = 0; a < t.rows.size(); ++a) {
    for (size_t b = 0; b < t.cols.size(); ++b) {
      const int64_t nab = t.n[a][b];
      if (nab == 0) continue;
      // p_ab * log(p_ab / (p_a p_b)) = (nab / n) log(n * nab / (na * nb)).
      mi += (nab / n) * (std::log(static_cast<double>(nab)) + std::log(n) -
                         std::log(static_cast<double>(t.rows[a])) -
                         std::log(static_cast<double>(t.cols[b])));
    }
  }
  mi = std::max(mi, 0.0);
  if (mi == 0.0) return 0.0;
  const double normalizer =
      0.5 * (Entropy(t.rows, t.total) + Entropy(t.cols, t.total));
  return mi / normalizer;
}

double AdjustedRandIndex(const std::vector<int32_t>& predicted,
                         const std::vector<int32_t>& truth) {
  const Contingency t = Tabulate(predicted, truth);
  // Pair confusion matrix of sklearn.metrics.pair_confusion_matrix, in
  // 128-bit integers: products reach N^4 (1e21 for N = 175,000).
  using I128 = __int128;
  I128 sum_squares = 0, sum_rows = 0, sum_cols = 0;
  for (const auto& row : t.n) {
    for (const int64_t v : row) sum_squares += static_cast<I128>(v) * v;
  }
  for (const int64_t v : t.rows) sum_rows += static_cast<I128>(v) * v;
  for (const int64_t v : t.cols) sum_cols += static_cast<I128>(v) * v;
  const I128 n = t.total;
  const I128 tp = sum_squares - n;
  const I128 fp = sum_cols - sum_squares;  // C[0, 1]
  const I128 fn = sum_rows - sum_squares;  // C[1, 0]
  const I128 tn = n * n - fp - fn - sum_squares;
  if (fn == 0 && fp == 0) return 1.0;
  const I128 num = 2 * (tp * tn - fn * fp);
  const I128 den = (tp + fn) * (fn + tn) + (tp + fp) * (fp + tn);
  return static_cast<double>(static_cast<long double>(num) /
                             static_cast<long double>(den));
}

double Purity(const std::vector<int32_t>& predicted,
              const std::vector<int32_t>& truth) {
  const Contingency t = Tabulate(predicted, truth);
  if (t.total == 0) return 0.0;
  int64_t hit = 0;
  for (size_t b = 0; b < t.cols.size(); ++b) {
    int64_t best = 0;
    for (size_t a = 0; a < t.rows.size(); ++a) best = std::max(best, t.n[a][b]);
    hit += best;
  }
  return static_cast<double>(hit) / static_cast<double>(t.total);
}

}  // namespace comand::clusters
