// Test items and their draws (evaluation.md §2.3): length rules, caption
// spans, crop lengths and offsets, the 1/3 "double" rate, determinism.

#include "stages/evaluate/test_items.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

namespace comand::evaluate {
namespace {

using stages::MotionRecord;
using stages::MotionStore;
using stages::Split;
using stages::StoredCaption;

MotionRecord Motion(int rows, Split split, std::vector<StoredCaption> caps) {
  MotionRecord m;
  m.split = split;
  m.features = RowMatrixXf::Zero(rows, 263);
  m.captions = std::move(caps);
  return m;
}

MotionStore Store() {
  MotionStore s;
  s.motions.push_back(Motion(120, Split::kTest, {{"a", "", 0, 0}}));
  s.motions.push_back(Motion(39, Split::kTest, {{"short", "", 0, 0}}));
  s.motions.push_back(Motion(200, Split::kTest, {{"long", "", 0, 0}}));
  // Spans only: two span items (one too short), no whole-motion item.
  s.motions.push_back(Motion(
      150, Split::kTest, {{"s1", "", 1.0f, 4.0f}, {"s2", "", 0.5f, 2.0f}}));
  s.motions.push_back(Motion(100, Split::kTrain, {{"train", "", 0, 0}}));
  // A span and two whole captions.
  s.motions.push_back(
      Motion(199,
             Split::kTest,
             {{"w1", "", 0, 0}, {"sp", "", 2.0f, 9.0f}, {"w2", "", 0, 0}}));
  return s;
}

TEST(TestItems, LengthRulesAndSpans) {
  int64_t dropped = -1;
  const std::vector<TestItem> items =
      BuildTestItems(Store(), Split::kTest, &dropped);
  ASSERT_EQ(items.size(), 4u);
  EXPECT_EQ(dropped, 3);  // 39 rows, 200 rows, the 1.5 s span
  EXPECT_EQ(items[0].motion, 0);
  EXPECT_EQ(items[0].num_rows, 120);
  EXPECT_EQ(items[1].motion, 3);  // span 1-4 s = rows [20, 80)
  EXPECT_EQ(items[1].first_row, 20);
  EXPECT_EQ(items[1].num_rows, 60);
  EXPECT_EQ(items[1].captions, std::vector<int>({0}));
  EXPECT_EQ(items[2].motion, 5);  // whole motion, captions 0 and 2
  EXPECT_EQ(items[2].first_row, 0);
  EXPECT_EQ(items[2].captions, std::vector<int>({0, 2}));
  EXPECT_EQ(items[3].first_row, 40);  // span 2-9 s
  EXPECT_EQ(items[3].num_rows, 140);
}

TEST(TestItems, CropLengthsAreTheTwoMultiplesOfFour) {
  EXPECT_EQ(CropLengths(199), std::vector<int>({196, 192}));
  EXPECT_EQ(CropLengths(40), std::vector<int>({40, 36}));
  EXPECT_EQ(CropLengths(43), std::vector<int>({40, 36}));
}

TEST(TestItems, DrawsFollowTheProtocol) {
  const std::vector<TestItem> items = BuildTestItems(Store(), Split::kTest);
  std::map<int, int> visits;
  int doubles = 0, total = 0;
  std::map<int, std::set<int>> captions_seen;
  for (int r = 0; r < 300; ++r) {
    const std::vector<ItemDraw> pass = DrawPass(items, 3, 11, r, 0);
    ASSERT_EQ(pass.size(), items.size() * 3);
    std::map<int, int> per_pass;
    for (const ItemDraw& d : pass) {
      const TestItem& it = items[d.item];
      ++per_pass[d.item];
      const std::vector<int> lengths = CropLengths(it.num_rows);
      ASSERT_TRUE(d.length == lengths[0] || d.length == lengths[1]);
      doubles += d.length == lengths[1];
      ++total;
      ASSERT_GE(d.start, 0);
      ASSERT_LE(d.start + d.length, it.num_rows);
      captions_seen[d.item].insert(d.caption);
      ASSERT_NE(std::find(it.captions.begin(), it.captions.end(), d.caption),
                it.captions.end());
    }
    for (const auto& [item, n] : per_pass) EXPECT_EQ(n, 3);
  }
  // P(double) = 1/3: 3,600 draws give a standard error of 0.008.
  EXPECT_NEAR(static_cast<double>(doubles) / total, 1.0 / 3.0, 0.03);
  EXPECT_EQ(captions_seen[2].size(), 2u);  // both whole captions drawn
}

TEST(TestItems, DrawsAreSeededByRunReplicationAndPass) {
  const std::vector<TestItem> items = BuildTestItems(Store(), Split::kTest);
  const auto key = [](const std::vector<ItemDraw>& p) {
    std::vector<int> k;
    for (const ItemDraw& d : p) {
      k.insert(k.end(), {d.item, d.caption, d.length, d.start});
    }
    return k;
  };
  const auto a = key(DrawPass(items, 4, 5, 2, 1));
  EXPECT_EQ(a, key(DrawPass(items, 4, 5, 2, 1)));
  EXPECT_NE(a, key(DrawPass(items, 4, 5, 2, 0)));
  EXPECT_NE(a, key(DrawPass(items, 4, 5, 3, 1)));
  EXPECT_NE(a, key(DrawPass(items, 4, 6, 2, 1)));
}

}  // namespace
}  // namespace comand::evaluate
