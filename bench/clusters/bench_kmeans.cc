// comand_bench_kmeans: k-means (K = 30, n_init = 10, max_iter 300, tol 1e-4,
// 2 threads) against scikit-learn's KMeans(algorithm="lloyd") on the same
// float32 data, a 40-component anisotropic Gaussian mixture in 24-d at the
// sizes of HumanML3D (175,000 latents) and Bandai (5,600). Prints one
// markdown row per size. The last row averages
// 8 seeds of the small set. Usage: comand_bench_kmeans [work_dir], or
// comand_bench_kmeans --phases [repeats] [threads] for our phase timings
// alone.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "pipeline/core/npy_io.h"
#include "stages/kmeans/kmeans.h"

namespace {

using comand::RowMatrixXf;

double Normal(std::mt19937_64* rng) {
  const double u1 = ((*rng)() >> 11) * 0x1.0p-53 + 0x1.0p-54;
  const double u2 = ((*rng)() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// 40 components: centres N(0, 2^2 I), per-axis scales in [0.3, 1.5] and a
// random rotation-free shear, unequal weights.
RowMatrixXf Mixture(int n, int d, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int m = 40;
  Eigen::MatrixXd centres(m, d), scales(m, d);
  Eigen::VectorXd weights(m);
  for (int c = 0; c < m; ++c) {
    for (int j = 0; j < d; ++j) {
      centres(c, j) = 2.0 * Normal(&rng);
      scales(c, j) = 0.3 + 1.2 * ((rng() >> 11) * 0x1.0p-53);
    }
    weights[c] = 0.5 + ((rng() >> 11) * 0x1.0p-53);
  }
  weights /= weights.sum();
  RowMatrixXf x(n, d);
  for (int i = 0; i < n; ++i) {
    double u = (rng() >> 11) * 0x1.0p-53;
    int c = 0;
    while (c + 1 < m && u >= weights[c]) u -= weights[c++];
    double prev = 0.0;
    for (int j = 0; j < d; ++j) {
      const double z = Normal(&rng) * scales(c, j);
      x(i, j) = static_cast<float>(centres(c, j) + z + 0.5 * prev);  // shear
      prev = z;
    }
  }
  return x;
}

const char* kScript = R"(import sys, time, numpy as np
from threadpoolctl import threadpool_limits
from sklearn.cluster import KMeans
x = np.load(sys.argv[1])
seeds = int(sys.argv[2])
times, inertias = [], []
with threadpool_limits(limits=2):
    for seed in range(seeds):
        t = time.perf_counter()
        km = KMeans(n_clusters=30, n_init=10, max_iter=300, tol=1e-4,
                    algorithm="lloyd", random_state=seed).fit(x)
        times.append(time.perf_counter() - t)
        inertias.append(km.inertia_)
print(np.mean(times), np.mean(inertias))
)";

std::string WithCommas(int n) {
  std::string s = std::to_string(n);
  for (int p = static_cast<int>(s.size()) - 3; p > 0; p -= 3) s.insert(p, ",");
  return s;
}

// One row; with seeds > 1, both sides report the mean time and inertia over
// seeds 0 .. seeds-1 (our seed, scikit-learn's random_state), which shows
// how much of an inertia gap is the luck of one seed.
void Row(int n, int seeds, const std::string& dir) {
  const int d = 24;
  const RowMatrixXf x = Mixture(n, d, 20261212 + n);
  const std::string npy = dir + "/kmeans_bench_" + std::to_string(n) + ".npy";
  comand::WriteNpy(npy,
                   comand::MakeNpy(comand::DType::kFloat32, {n, d}, x.data()));
  comand::clusters::KMeansOptions options;  // K 30, n_init 10, 300, 1e-4
  options.threads = 2;
  double ours = 0.0, inertia = 0.0;
  comand::clusters::KMeansResult r;
  for (int seed = 0; seed < seeds; ++seed) {
    options.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    r = comand::clusters::KMeans(x, options);
    ours += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count() /
            seeds;
    inertia += r.inertia / seeds;
  }
  const std::string script = dir + "/kmeans_bench.py";
  std::ofstream(script) << kScript;
  const std::string cmd =
      "OMP_NUM_THREADS=2 OPENBLAS_NUM_THREADS=2 /usr/bin/python3 " + script +
      " " + npy + " " + std::to_string(seeds);
  double sk_time = NAN, sk_inertia = NAN;
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    if (std::fscanf(pipe, "%lf %lf", &sk_time, &sk_inertia) != 2) sk_time = NAN;
    pclose(pipe);
  }
  char line[512];
  std::snprintf(
      line,
      sizeof(line),
      "| clusters | k-means K=30 n_init=10, %s x %d, 2 threads%s | %.2f s "
      "(inertia %.3e) | %.2f s, inertia %.3e (scikit-learn) | %.2fx "
      "time, %.3fx inertia |",
      WithCommas(n).c_str(),
      d,
      seeds > 1 ? (", mean of seeds 0-" + std::to_string(seeds - 1)).c_str()
                : "",
      ours,
      inertia,
      sk_time,
      sk_inertia,
      ours / sk_time,
      inertia / sk_inertia);
  std::cout << line << std::endl;
  std::cerr << "  ours: best_init " << r.best_init << ", " << r.iterations
            << " iterations; phases summed over restarts: seeding "
            << r.seeding_seconds << " s, first assignment "
            << r.first_assign_seconds << " s, Lloyd " << r.lloyd_seconds
            << " s\n";
}

// Ours only on the HumanML3D-sized set, `repeats` times: wall and process
// CPU seconds (the CPU time is steadier on a shared machine) and the phase
// timings, wall seconds summed over the restarts.
void Phases(int n, int repeats, int threads) {
  const RowMatrixXf x = Mixture(n, 24, 20261212 + n);
  comand::clusters::KMeansOptions options;
  options.threads = threads;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const comand::clusters::KMeansResult r =
        comand::clusters::KMeans(x, options);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    std::printf(
        "n %d threads %d: %.3f s wall, %.3f s cpu, inertia %.6e, it %d | "
        "seeding "
        "%.3f, first assign %.3f, lloyd %.3f (thread-s)\n",
        n,
        threads,
        s,
        cpu,
        r.inertia,
        r.iterations,
        r.seeding_seconds,
        r.first_assign_seconds,
        r.lloyd_seconds);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--phases") {
    const int repeats = argc > 2 ? std::stoi(argv[2]) : 3;
    const int threads = argc > 3 ? std::stoi(argv[3]) : 2;
    Phases(175000, repeats, threads);
    return 0;
  }
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  Row(175000, 1, dir);
  Row(5600, 1, dir);
  Row(5600, 8, dir);
  return 0;
}
