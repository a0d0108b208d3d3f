// comand_bench_matching: latent matching on 165,000 x 24 normalised latents
// (the HumanML3D-sized database of models.md §5), 2 threads. Prints Markdown
// rows: the FLANN build and the rebuild on load, then per query set the
// queries/s of FLANN (4 trees; 256, 1,024 and 4,096 checks) against exact
// brute force, with FLANN's recall@1 against exact. The data is a
// 40-component anisotropic Gaussian mixture, z-scored per dimension like the
// latents; the query sets are database rows plus N(0, 0.2^2) noise (predicted
// latents near the data) and fresh draws from the mixture (harder).
// Usage: comand_bench_matching [work_dir]

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "stages/matching/latent_matcher.h"

namespace {

using comand::RowMatrixXf;
using comand::matching::LatentMatcher;
using comand::matching::MatchOptions;

constexpr int kThreads = 2;

double Normal(std::mt19937_64* rng) {
  const double u1 = ((*rng)() >> 11) * 0x1.0p-53 + 0x1.0p-54;
  const double u2 = ((*rng)() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Rows [0, n) of a 40-component mixture (centres N(0, 2^2 I), per-axis
// scales in [0.3, 1.5], a shear), each draw `rng`'s next.
class Mixture {
 public:
  Mixture(int d, uint64_t seed) : d_(d), rng_(seed) {
    centres_.resize(kComponents, d);
    scales_.resize(kComponents, d);
    for (int c = 0; c < kComponents; ++c) {
      for (int j = 0; j < d; ++j) {
        centres_(c, j) = 2.0 * Normal(&rng_);
        scales_(c, j) = 0.3 + 1.2 * ((rng_() >> 11) * 0x1.0p-53);
      }
    }
  }
  RowMatrixXf Draw(int n) {
    RowMatrixXf x(n, d_);
    for (int i = 0; i < n; ++i) {
      const int c = static_cast<int>(rng_() % kComponents);
      double prev = 0.0;
      for (int j = 0; j < d_; ++j) {
        const double z = Normal(&rng_) * scales_(c, j);
        x(i, j) = static_cast<float>(centres_(c, j) + z + 0.5 * prev);
        prev = z;
      }
    }
    return x;
  }

 private:
  static constexpr int kComponents = 40;
  int d_;
  std::mt19937_64 rng_;
  Eigen::MatrixXd centres_, scales_;
};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

std::string WithCommas(int64_t n) {
  std::string s = std::to_string(n);
  for (int p = static_cast<int>(s.size()) - 3; p > 0; p -= 3) s.insert(p, ",");
  return s;
}

void Print(const char* format, ...) __attribute__((format(printf, 1, 2)));
void Print(const char* format, ...) {
  char line[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof(line), format, args);
  va_end(args);
  std::cout << line << std::endl;
}

// One query set: exact once, then FLANN at three check budgets.
void QueryRows(const RowMatrixXf& db,
               const RowMatrixXf& q,
               const std::string& name) {
  MatchOptions exact_options;
  exact_options.exact = true;
  const LatentMatcher exact(db, exact_options, 0);
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<int64_t> truth = exact.Nearest(q, kThreads);
  const double exact_qps = q.rows() / Seconds(t0);
  for (int checks : {256, 1024, 4096}) {
    MatchOptions o;
    o.checks = checks;
    const LatentMatcher flann(db, o, 1);
    t0 = std::chrono::steady_clock::now();
    const std::vector<int64_t> found = flann.Nearest(q, kThreads);
    const double qps = q.rows() / Seconds(t0);
    int64_t hits = 0;
    for (size_t j = 0; j < found.size(); ++j) hits += found[j] == truth[j];
    Print(
        "| matching | nearest of %s %s, %s x %d, FLANN 4 trees %s checks, %d "
        "threads | %.0f queries/s, recall@1 %.4f | %.0f queries/s (exact) | "
        "%.1fx |",
        WithCommas(q.rows()).c_str(),
        name.c_str(),
        WithCommas(db.rows()).c_str(),
        static_cast<int>(db.cols()),
        WithCommas(checks).c_str(),
        kThreads,
        qps,
        static_cast<double>(hits) / q.rows(),
        exact_qps,
        qps / exact_qps);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  const int n = 165000, d = 24;
  Mixture mixture(d, 20261212);
  RowMatrixXf db = mixture.Draw(n);
  RowMatrixXf fresh = mixture.Draw(5000);
  // z-score per dimension with the database's statistics, like the latents.
  const Eigen::RowVectorXf mean = db.colwise().mean();
  const Eigen::RowVectorXf sd =
      ((db.rowwise() - mean).array().square().colwise().mean()).sqrt();
  db = ((db.rowwise() - mean).array().rowwise() / sd.array()).matrix();
  fresh = ((fresh.rowwise() - mean).array().rowwise() / sd.array()).matrix();
  std::mt19937_64 rng(7);
  RowMatrixXf near(5000, d);
  for (int i = 0; i < near.rows(); ++i) {
    const int64_t r = static_cast<int64_t>(rng() % n);
    for (int j = 0; j < d; ++j)
      near(i, j) = db(r, j) + static_cast<float>(0.2 * Normal(&rng));
  }

  auto t0 = std::chrono::steady_clock::now();
  const LatentMatcher built(db, MatchOptions(), 1);
  const double build = Seconds(t0);
  const std::string path = dir + "/matching_bench_index.h5";
  t0 = std::chrono::steady_clock::now();
  built.Save(path);
  const double save = Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const LatentMatcher loaded = LatentMatcher::Load(path);
  const double load = Seconds(t0);
  std::remove(path.c_str());
  Print(
      "| matching | FLANN index of %s x %d, 4 trees: build / save / load "
      "(rebuild + fingerprint) | %.2f s / %.2f s / %.2f s | - | - |",
      WithCommas(n).c_str(),
      d,
      build,
      save,
      load);
  QueryRows(db, near, "queries near the data");
  QueryRows(db, fresh, "fresh mixture draws");
  return 0;
}
