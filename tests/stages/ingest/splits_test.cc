#include "stages/ingest/splits.h"

#include <map>

#include <gtest/gtest.h>

namespace comand::stages {
namespace {

TEST(StratifiedSplits, EightyTenTenPerLabel) {
  std::vector<std::string> labels;
  for (int i = 0; i < 30; ++i) labels.push_back("walk");
  for (int i = 0; i < 10; ++i) labels.push_back("kick");
  labels.push_back("rare");
  const auto s = StratifiedSplits(labels, {0.8, 0.1, 0.1}, 5);
  std::map<std::string, std::array<int, 3>> counts;
  for (size_t i = 0; i < labels.size(); ++i)
    counts[labels[i]][static_cast<int>(s[i])]++;
  EXPECT_EQ(counts["walk"], (std::array<int, 3>{24, 3, 3}));
  EXPECT_EQ(counts["kick"], (std::array<int, 3>{8, 1, 1}));
  EXPECT_EQ(counts["rare"], (std::array<int, 3>{1, 0, 0}));
}

TEST(StratifiedSplits, DeterministicBySeed) {
  std::vector<std::string> labels(50, "a");
  EXPECT_EQ(StratifiedSplits(labels, {0.8, 0.1, 0.1}, 1),
            StratifiedSplits(labels, {0.8, 0.1, 0.1}, 1));
  EXPECT_NE(StratifiedSplits(labels, {0.8, 0.1, 0.1}, 1),
            StratifiedSplits(labels, {0.8, 0.1, 0.1}, 2));
}

}  // namespace
}  // namespace comand::stages
