#include "eval/legacy_random.h"

#include <vector>

#include <gtest/gtest.h>

#include "pipeline/core/error.h"

namespace comand::eval {
namespace {

// Expected values printed by numpy 1.24 (np.random.RandomState).
TEST(LegacyRandomState, PermutationMatchesNumpy) {
  LegacyRandomState rng(0);
  EXPECT_EQ(rng.Permutation(10),
            (std::vector<int64_t>{2, 8, 4, 9, 1, 6, 7, 3, 0, 5}));
  LegacyRandomState top(4294967295u);
  EXPECT_EQ(top.Permutation(17),
            (std::vector<int64_t>{
                8, 1, 5, 14, 10, 15, 16, 13, 11, 9, 6, 0, 4, 7, 12, 2, 3}));
}

TEST(LegacyRandomState, ChoiceMatchesNumpy) {
  // RandomState(1234).choice(4384, 5, replace=False), twice.
  LegacyRandomState rng(1234);
  EXPECT_EQ(rng.Choice(4384, 5),
            (std::vector<int64_t>{1421, 1370, 1160, 1925, 2050}));
  EXPECT_EQ(rng.Choice(4384, 5),
            (std::vector<int64_t>{2040, 889, 2443, 2708, 3717}));
}

TEST(LegacyRandomState, StreamIsMt19937) {
  LegacyRandomState rng(5489u);
  EXPECT_EQ(rng.NextUint32(), 3499211612u);  // the standard's first output
}

TEST(LegacyRandomState, IntervalStaysInRange) {
  LegacyRandomState rng(3);
  for (uint32_t max : {0u, 1u, 2u, 5u, 31u, 32u, 1000u}) {
    for (int i = 0; i < 200; ++i) EXPECT_LE(rng.Interval(max), max);
  }
}

TEST(LegacyRandomState, RejectsTooLargeChoice) {
  LegacyRandomState rng(0);
  EXPECT_THROW(rng.Choice(3, 4), InputError);
  EXPECT_THROW(rng.Choice(3, -1), InputError);
}

}  // namespace
}  // namespace comand::eval
