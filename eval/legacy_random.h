#pragma once
// numpy's legacy RandomState draws on std::mt19937 (evaluation.md §5.11), so
// Diversity and MultiModality pick the same pairs as the official code run
// right after np.random.seed(seed): for a 32-bit seed, std::mt19937(seed)
// gives numpy's 32-bit stream, and choice(n, k, replace=False) is the first
// k entries of permutation(n).

#include <cstdint>
#include <random>
#include <vector>

namespace comand::eval {

class LegacyRandomState {
 public:
  // numpy.random.RandomState(seed) for 0 <= seed < 2^32 (init_genrand).
  explicit LegacyRandomState(uint32_t seed) : engine_(seed) {}

  // Next raw 32-bit word (numpy's random_uint32 / next_uint32).
  uint32_t NextUint32() { return static_cast<uint32_t>(engine_()); }

  // Uniform in [0, max] by masked rejection: the smallest all-ones mask
  // >= max, 32-bit words ANDed with it until one is <= max
  // (numpy random_interval for max < 2^32).
  uint32_t Interval(uint32_t max);

  // numpy permutation(n): 0..n-1 shuffled from the top, for i = n-1 .. 1
  // swap a[i] and a[Interval(i)]. n < 2^32.
  std::vector<int64_t> Permutation(int64_t n);

  // numpy choice(n, k, replace=False): Permutation(n) cut to k entries.
  // Requires 0 <= k <= n (InputError otherwise).
  std::vector<int64_t> Choice(int64_t n, int64_t k);

 private:
  std::mt19937 engine_;
};

}  // namespace comand::eval
