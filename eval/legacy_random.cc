#include "eval/legacy_random.h"

#include <string>
#include <utility>

#include "pipeline/core/error.h"

namespace comand::eval {

uint32_t LegacyRandomState::Interval(uint32_t max) {
  if (max == 0) return 0;
  uint32_t mask = max;
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  uint32_t value;
  while ((value = NextUint32() & mask) > max) {
  }
  return value;
}

std::vector<int64_t> LegacyRandomState::Permutation(int64_t n) {
  if (n < 0 || n > static_cast<int64_t>(UINT32_MAX)) {
    throw InputError(
        "eval",
        "Permutation",
        "population " + std::to_string(n) + " outside [0, 2^32 - 1]");
  }
  std::vector<int64_t> a(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) a[i] = i;
  for (int64_t i = n - 1; i >= 1; --i) {
    const int64_t j = Interval(static_cast<uint32_t>(i));
    std::swap(a[i], a[j]);
  }
  return a;
}

std::vector<int64_t> LegacyRandomState::Choice(int64_t n, int64_t k) {
  if (k < 0 || k > n) {
    throw InputError("eval",
                     "Choice",
                     "cannot draw " + std::to_string(k) +
                         " without replacement from " + std::to_string(n));
  }
  std::vector<int64_t> a = Permutation(n);
  a.resize(static_cast<size_t>(k));
  return a;
}

}  // namespace comand::eval
