#pragma once
// Synthetic normalised latents for the matching tests: clustered Gaussian
// blobs like the PAE latents (each clip's latents near a few points).

#include <cmath>
#include <cstdint>
#include <random>

#include "pipeline/core/eigen_types.h"

namespace comand::matching::testing {

// Standard normal from a portable generator (Box-Muller on 53-bit uniforms).
inline double Normal(std::mt19937_64* rng) {
  const double u1 = ((*rng)() >> 11) * 0x1.0p-53 + 0x1.0p-54;
  const double u2 = ((*rng)() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// [n, d]: `blobs` centres N(0, I), members centre + N(0, sigma^2 I).
inline RowMatrixXf Blobs(
    int64_t n, int d, int blobs, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  RowMatrixXf centres(blobs, d);
  for (int b = 0; b < blobs; ++b)
    for (int j = 0; j < d; ++j)
      centres(b, j) = static_cast<float>(Normal(&rng));
  RowMatrixXf x(n, d);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t b = static_cast<int64_t>(rng() % blobs);
    for (int j = 0; j < d; ++j)
      x(i, j) = static_cast<float>(centres(b, j) + sigma * Normal(&rng));
  }
  return x;
}

// [m, d]: random rows of `x` plus N(0, noise^2 I).
inline RowMatrixXf QueriesNear(const RowMatrixXf& x,
                               int64_t m,
                               double noise,
                               uint64_t seed) {
  std::mt19937_64 rng(seed);
  RowMatrixXf q(m, x.cols());
  for (int64_t i = 0; i < m; ++i) {
    const int64_t r = static_cast<int64_t>(rng() % x.rows());
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      q(i, j) = static_cast<float>(x(r, j) + noise * Normal(&rng));
  }
  return q;
}

}  // namespace comand::matching::testing
