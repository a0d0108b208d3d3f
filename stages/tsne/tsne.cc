#include "stages/tsne/tsne.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/parallel.h"
#include "stages/tsne/tsne_gradient.h"

namespace comand::tsne {
namespace {

constexpr double kMinGain = 0.01;  // sklearn's min_gain
constexpr int kMaxSearchSteps = 200;
constexpr double kEntropyTolerance = 1e-9;  // nats

template <typename T>
std::string Str(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Chooses beta so that the entropy of p_j ~ exp(-beta d_j) equals
// log(perplexity); writes the normalised row to *p. `d` are squared
// distances shifted by their minimum (the shift cancels in the
// normalisation and keeps the largest term at exp(0) = 1).
void CalibrateRow(const std::vector<double>& d,
                  double perplexity,
                  std::vector<double>* p) {
  const double target = std::log(perplexity);
  double beta = 1, lo = 0, hi = HUGE_VAL;
  const size_t k = d.size();
  p->resize(k);
  for (int step = 0; step < kMaxSearchSteps; ++step) {
    double sum = 0, weighted = 0;
    for (size_t j = 0; j < k; ++j) {
      const double e = std::exp(-beta * d[j]);
      (*p)[j] = e;
      sum += e;
      weighted += e * d[j];
    }
    // H = log(sum) + beta * E[d] for p = e / sum.
    const double entropy = std::log(sum) + beta * weighted / sum;
    const double diff = entropy - target;
    if (std::abs(diff) < kEntropyTolerance) break;
    if (diff > 0) {  // too flat: sharpen
      lo = beta;
      beta = std::isinf(hi) ? beta * 2 : 0.5 * (beta + hi);
    } else {
      hi = beta;
      beta = 0.5 * (beta + lo);
    }
  }
  const double sum = std::accumulate(p->begin(), p->end(), 0.0);
  for (double& v : *p) v /= sum;
}

void CheckInput(const RowMatrixXf& x,
                const TsneOptions& options,
                const std::string& source) {
  if (x.rows() < 4) {
    throw InputError(source,
                     "x",
                     "expected at least 4 points [N >= 4, d], got [" +
                         Str(x.rows()) + ", " + Str(x.cols()) + "]");
  }
  if (x.cols() < 1) {
    throw InputError(source, "x", "expected at least 1 column, got 0");
  }
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      if (!std::isfinite(x(i, c))) {
        throw InputError(source,
                         "x",
                         "non-finite value " + Str(x(i, c)) + " at row " +
                             Str(i) + ", column " + Str(c));
      }
    }
  }
  if (!(options.perplexity < static_cast<double>(x.rows()))) {
    throw InputError(
        source,
        "tsne.perplexity",
        "must be < N = " + Str(x.rows()) + ", got " + Str(options.perplexity));
  }
}

// Seeded N(0, 1) by Box-Muller: std::normal_distribution is
// implementation-defined, this is the same on every standard library.
RowMatrixXd GaussianInit(Eigen::Index n, uint64_t seed, double stddev) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng]() {  // [0, 1) with 53 random bits
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  RowMatrixXd y(n, 2);
  double* out = y.data();
  for (Eigen::Index k = 0; k < 2 * n; k += 2) {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    out[k] = stddev * r * std::cos(2.0 * M_PI * u2);
    out[k + 1] = stddev * r * std::sin(2.0 * M_PI * u2);
  }
  return y;
}

// sklearn's _gradient_descent for one phase: update and gains start afresh.
template <typename GradientFn>
void DescentPhase(int steps,
                  double momentum,
                  double learning_rate,
                  const GradientFn& gradient,
                  RowMatrixXd* y) {
  const Eigen::Index n = y->rows();
  RowMatrixXd update = RowMatrixXd::Zero(n, 2);
  RowMatrixXd gains = RowMatrixXd::Ones(n, 2);
  RowMatrixXd grad(n, 2);
  for (int step = 0; step < steps; ++step) {
    gradient(*y, &grad);
    for (Eigen::Index k = 0; k < 2 * n; ++k) {
      double& g = gains.data()[k];
      const double gk = grad.data()[k];
      double& u = update.data()[k];
      // Delta-bar-delta: grow the gain while the step keeps its direction.
      g = (u * gk < 0.0) ? g + 0.2 : g * 0.8;
      g = std::max(g, kMinGain);
      u = momentum * u - learning_rate * g * gk;
      y->data()[k] += u;
    }
  }
}

}  // namespace

void TsneOptions::Check(const std::string& source) const {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(source, "tsne." + field, problem);
  };
  if (!(perplexity > 0) || !std::isfinite(perplexity))
    fail("perplexity", "must be > 0, got " + Str(perplexity));
  if (iterations < 1)
    fail("iterations", "must be >= 1, got " + Str(iterations));
  if (!std::isfinite(learning_rate))
    fail("learning_rate", "must be finite, got " + Str(learning_rate));
  if (!(early_exaggeration > 0) || !std::isfinite(early_exaggeration))
    fail("early_exaggeration", "must be > 0, got " + Str(early_exaggeration));
  if (exaggeration_iterations < 0 || exaggeration_iterations > iterations)
    fail("exaggeration_iterations",
         "must be in [0, iterations = " + Str(iterations) + "], got " +
             Str(exaggeration_iterations));
  if (!(theta >= 0) || !std::isfinite(theta))
    fail("theta", "must be >= 0, got " + Str(theta));
}

SparseMatrixD ConditionalAffinities(const RowMatrixXf& x,
                                    double perplexity,
                                    int num_neighbors,
                                    int threads) {
  const Eigen::Index n = x.rows();
  CHECK_GE(num_neighbors, 1);
  CHECK_LT(num_neighbors, n);
  const int k = num_neighbors;
  const RowMatrixXd xd = x.cast<double>();
  // Row i's neighbours and affinities, written by item i only.
  std::vector<int> cols(static_cast<size_t>(n) * k);
  std::vector<double> vals(static_cast<size_t>(n) * k);
  ParallelFor(n, threads, Schedule::kStatic, [&](int64_t i) {
    std::vector<std::pair<double, int>> dist;
    dist.reserve(n - 1);
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      dist.emplace_back((xd.row(j) - xd.row(i)).squaredNorm(),
                        static_cast<int>(j));
    }
    // Pairs compare by distance, then index: a total order, no ties.
    if (k < n - 1) {
      std::nth_element(dist.begin(), dist.begin() + k, dist.end());
      dist.resize(k);
    }
    std::sort(dist.begin(), dist.end(), [](const auto& a, const auto& b) {
      return a.second < b.second;  // columns ascending for the CSR insert
    });
    double d_min = HUGE_VAL;
    for (const auto& e : dist) d_min = std::min(d_min, e.first);
    std::vector<double> d(k), p;
    for (int m = 0; m < k; ++m) d[m] = dist[m].first - d_min;
    CalibrateRow(d, perplexity, &p);
    for (int m = 0; m < k; ++m) {
      cols[i * k + m] = dist[m].second;
      vals[i * k + m] = p[m];
    }
  });
  SparseMatrixD out(n, n);
  out.reserve(Eigen::VectorXi::Constant(n, k));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int m = 0; m < k; ++m) {
      out.insert(i, cols[i * k + m]) = vals[i * k + m];
    }
  }
  out.makeCompressed();
  return out;
}

SparseMatrixD SymmetrizeAffinities(const SparseMatrixD& conditional) {
  const SparseMatrixD transposed = conditional.transpose();
  SparseMatrixD joint = conditional + transposed;
  const double total = std::max(joint.sum(), 1e-300);
  joint /= total;
  return joint;
}

RowMatrixXf Tsne(const RowMatrixXf& x,
                 const TsneOptions& options,
                 const std::string& source) {
  options.Check(source);
  CheckInput(x, options, source);
  const Eigen::Index n = x.rows();
  const bool exact = n < options.exact_below;
  const int neighbors =
      exact ? static_cast<int>(n - 1)
            : static_cast<int>(std::min<double>(
                  n - 1, std::floor(3 * options.perplexity + 1)));
  const double learning_rate =
      options.learning_rate > kAutoLearningRate
          ? options.learning_rate
          : std::max(n / options.early_exaggeration / 4.0, 50.0);
  VLOG(1) << "tsne: N = " << n << ", d = " << x.cols() << ", "
          << (exact ? "exact" : "Barnes-Hut") << ", " << neighbors
          << " neighbours, learning rate " << learning_rate;

  const SparseMatrixD joint = SymmetrizeAffinities(
      ConditionalAffinities(x, options.perplexity, neighbors, options.threads));
  RowMatrixXf dense_p;
  if (exact) dense_p = RowMatrixXd(joint).cast<float>();

  RowMatrixXd y = GaussianInit(n, options.seed, 1e-4);
  auto run_phase = [&](int steps, double momentum, double exaggeration) {
    auto gradient = [&](const RowMatrixXd& at, RowMatrixXd* grad) {
      if (exact) {
        internal::ExactGradient(
            dense_p, at, exaggeration, options.threads, grad);
      } else {
        internal::BarnesHutGradient(
            joint, at, exaggeration, options.theta, options.threads, grad);
      }
    };
    DescentPhase(steps, momentum, learning_rate, gradient, &y);
  };
  run_phase(options.exaggeration_iterations, 0.5, options.early_exaggeration);
  run_phase(options.iterations - options.exaggeration_iterations, 0.8, 1.0);
  return y.cast<float>();
}

}  // namespace comand::tsne
