#pragma once
// Random embeddings for the eval tests.

#include <cstdint>
#include <random>

#include "eval/metrics.h"

namespace comand::eval::testing {

// [n, d] standard normal entries, scaled, from std::mt19937(seed).
template <typename Scalar>
RowMatrix<Scalar> RandomNormal(int64_t n,
                               int64_t d,
                               uint32_t seed,
                               double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  RowMatrix<Scalar> m(n, d);
  for (int64_t i = 0; i < m.size(); ++i) {
    m.data()[i] = static_cast<Scalar>(normal(rng));
  }
  return m;
}

}  // namespace comand::eval::testing
